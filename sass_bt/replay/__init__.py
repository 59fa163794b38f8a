"""Watch a run: a self-contained HTML replay, an animation, and the timeline they read.

``timeline`` records what the trace does not (fleet energy per tick, every counted event
and the scene); ``data`` loads a run directory; ``html`` writes the browser replay;
``animate`` writes a GIF or MP4.
"""
