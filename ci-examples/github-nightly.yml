# gtt's nightly fidelity suite as a GitHub Actions workflow. Copy it to
# .github/workflows/gtt-nightly.yml in a repository holding gtt (or a fork
# with your own aircraft and suite). It flies every case of
# tests/fidelity/nightly.toml in 6-DOF at 03:17 UTC each night (and on
# demand), keeps junit.xml, report.md and every run folder as artifacts,
# and fails the job if any check fails (gtt fidelity exits 1).
name: gtt nightly fidelity

on:
  schedule:
    - cron: "17 3 * * *"
  workflow_dispatch:

permissions:
  contents: read

jobs:
  nightly:
    runs-on: ubuntu-24.04
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4

      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"

      - uses: dtolnay/rust-toolchain@stable

      - name: The pinned jsbsim, where gtt looks for it
        run: |
          python3.11 -m venv .venv-jsbsim
          .venv-jsbsim/bin/python -m pip install -r requirements-jsbsim.txt
          echo "GTT_NO_PROVISION=1" >> "$GITHUB_ENV"

      - name: Build
        run: cargo build --release --locked

      - name: Nightly suite
        run: cargo run --release --locked -- fidelity --suite tests/fidelity/nightly.toml --out runs/nightly --jobs 2

      - name: Keep the report, even when a check failed
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gtt-nightly-${{ github.run_number }}
          path: |
            runs/nightly/junit.xml
            runs/nightly/report.md
            runs/nightly/*/
          if-no-files-found: error
          retention-days: 30
