"""``sass replay RUN_DIR``: watch a run in the browser, or as a GIF or MP4."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..errors import SassError

HTML_NAME = "replay.html"


def register(subparsers: Any) -> None:
    r = subparsers.add_parser(
        "replay",
        help="write a run's replay: one self-contained HTML page, or a GIF/MP4",
        description="Replay a `sass run --out DIR` run: an HTML page that works offline "
        "(timeline slider, energy and conflicts over time, each robot's tree), or an "
        "animation with --gif/--mp4.",
    )
    r.add_argument("run_dir", metavar="RUN_DIR", help="a run's --out directory")
    r.add_argument(
        "-o", "--output", metavar="OUT.html", help=f"HTML file (default: RUN_DIR/{HTML_NAME})"
    )
    r.add_argument("--gif", metavar="OUT.gif", help="write an animated GIF instead")
    r.add_argument("--mp4", metavar="OUT.mp4", help="write an MP4 (needs ffmpeg) instead")
    r.add_argument(
        "--scenario", metavar="FILE", help="the run's scenario, for runs without timeline.json.gz"
    )
    r.add_argument("--fps", type=int, default=10, help="animation frames per second (default: 10)")
    r.add_argument(
        "--frames",
        type=int,
        default=120,
        help="at most this many animation frames, evenly over the run (default: 120)",
    )
    r.set_defaults(func=cmd_replay)


def cmd_replay(args: argparse.Namespace) -> int:
    from ..replay import data, html

    run = data.load_run(args.run_dir, scenario=args.scenario)
    if args.fps < 1 or args.frames < 2:
        raise SassError("--fps must be at least 1 and --frames at least 2")
    if args.gif or args.mp4:
        from ..replay import animate

        for path, writer in ((args.gif, "gif"), (args.mp4, "mp4")):
            if path:
                out = animate.write_animation(
                    run, path, writer=writer, fps=args.fps, max_frames=args.frames
                )
                print(f"wrote {out} ({out.stat().st_size / 1024:.0f} KB)")
        if not args.output:
            return 0
    out = html.write_html(run, Path(args.output) if args.output else Path(args.run_dir) / HTML_NAME)
    print(f"wrote {out} ({out.stat().st_size / 1024:.0f} KB)")
    return 0
