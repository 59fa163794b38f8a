"""The simulator: the world, the robot-protocol implementation, the loop, metrics and trace."""
