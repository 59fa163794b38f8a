"""A distributed runtime: one world process and one process per robot, over Zenoh.

Each robot process ticks its own tree against :class:`~sass_bt.runtime.robot.NetworkRobot`
(the :class:`~sass_bt.behaviours.protocol.RobotProtocol` over the network) and runs DCM
with its neighbours by publish/subscribe; the world process keeps the clock, the physics
and the books of the simulator. See ``docs/runtime.md``.
"""
