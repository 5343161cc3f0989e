"""``kinematics verify``: run the shipped checks on one arm in a child pytest and report them."""
