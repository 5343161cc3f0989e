# Copy to .github/workflows/kinematics.yml in your robot repository.
#
# It gates every push and pull request on the arm checks of arm-kinematics-gate: `pytest` runs
# them on every arm listed in [tool.kinematics] specs of your pyproject.toml (written by
# `kinematics init`), and `kinematics verify` writes the readable report, kept as an artifact.
# On a pull request, the job's summary shows what the pull request does to the kinematics of
# every arm (`kinematics diff --rev` against its base, as a markdown comment).
name: kinematics

on:
  push:
  pull_request:

jobs:
  gate:
    runs-on: ubuntu-latest
    timeout-minutes: 30
    env:
      # ci: derandomised (a failure reproduces), no deadline; `thorough` for nightly runs.
      HYPOTHESIS_PROFILE: ci
    steps:
      - uses: actions/checkout@v4
        with:
          # The whole history: the diff compiles every arm from the base revision's own files.
          fetch-depth: 0
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      # Install the gate: from an index, or a wheel you keep (pip install wheels/arm_kinematics_gate-*.whl),
      # or a tag of its repository (pip install "arm-kinematics-gate @ git+https://...@v0.2.0").
      - run: pip install arm-kinematics-gate
      # What the pull request does to each arm's kinematics, into the job summary. Exit 1 (a
      # change) is the gate's to judge, in the next step; 2 (bad input) fails here.
      - if: github.event_name == 'pull_request'
        run: kinematics diff --rev "${{ github.event.pull_request.base.sha }}" --format markdown >> "$GITHUB_STEP_SUMMARY" || test $? -eq 1
      # The gate itself: exit 1 when the kinematics changed or a check failed.
      - run: pytest
      # The report of every check, its figures and plots (reports/verify-<MJCF stem>.md).
      - run: kinematics verify
        if: always()
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: kinematics-report
          path: reports/
