"""``python -m arm_kinematics_gate``: the command line."""

import sys

from arm_kinematics_gate.cli.main import main

sys.exit(main())
