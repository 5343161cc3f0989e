"""The ``kinematics`` command line: parser, commands and their output."""
