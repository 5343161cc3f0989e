# Copy to .github/workflows/kinematics-nightly.yml in your robot repository.
#
# Every night, the thorough search (2,000 examples a property) on every arm of
# [tool.kinematics] specs, one job per arm so that many arms take the time of one: the `arms`
# job lists them (`kinematics arms --json`), the `verify` job runs once per arm and uploads
# its report, and the `summary` job merges the reports into one table in the run's summary
# (`kinematics verify --merge`), arm by arm: verdict, counts, headline figures, links.
name: kinematics-nightly

on:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch:

jobs:
  arms:
    runs-on: ubuntu-latest
    outputs:
      matrix: ${{ steps.arms.outputs.matrix }}
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: pip install arm-kinematics-gate
      - id: arms
        run: echo "matrix=$(kinematics arms --json)" >> "$GITHUB_OUTPUT"

  verify:
    needs: arms
    runs-on: ubuntu-latest
    timeout-minutes: 120
    strategy:
      fail-fast: false
      matrix:
        arm: ${{ fromJSON(needs.arms.outputs.matrix) }}
    env:
      HYPOTHESIS_PROFILE: thorough
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: pip install arm-kinematics-gate
      # One arm, its checks on all the job's cores; the report goes to reports/<arm>/.
      - run: kinematics verify "${{ matrix.arm.spec }}" --profile thorough -n auto --output-dir "reports/${{ matrix.arm.name }}"
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: kinematics-${{ matrix.arm.name }}
          path: reports/${{ matrix.arm.name }}/

  summary:
    needs: verify
    if: always()
    runs-on: ubuntu-latest
    steps:
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: pip install arm-kinematics-gate
      - uses: actions/download-artifact@v4
        with:
          pattern: kinematics-*
          path: reports/arms
      # Exit 1 when an arm failed, after the table is written.
      - run: kinematics verify --merge reports/arms --output-dir reports
      - run: cat reports/verify-summary.md >> "$GITHUB_STEP_SUMMARY"
        if: always()
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: kinematics-summary
          path: reports/
