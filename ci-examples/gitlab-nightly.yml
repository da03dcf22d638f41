# gtt's nightly fidelity suite as a GitLab CI job. Include it from your
# .gitlab-ci.yml (include: local: ci-examples/gitlab-nightly.yml) and add a
# pipeline schedule (CI/CD > Schedules, e.g. "17 3 * * *"). It runs only in
# scheduled (or manually started web) pipelines, flies every case of
# tests/fidelity/nightly.toml in 6-DOF, keeps junit.xml (shown in the
# pipeline's Tests tab), report.md and every run folder as artifacts, and
# fails the job if any check fails (gtt fidelity exits 1).
gtt-nightly:
  image: rust:1-bookworm
  stage: test
  timeout: 1h
  rules:
    - if: '$CI_PIPELINE_SOURCE == "schedule"'
    - if: '$CI_PIPELINE_SOURCE == "web"'
      when: manual
  variables:
    GTT_NO_PROVISION: "1"
  before_script:
    - apt-get update -qq && apt-get install -y -qq python3 python3-venv
    - python3 -m venv .venv-jsbsim
    - .venv-jsbsim/bin/python -m pip install -r requirements-jsbsim.txt
  script:
    - cargo run --release --locked -- fidelity --suite tests/fidelity/nightly.toml --out runs/nightly --jobs 2
  artifacts:
    when: always
    expire_in: 30 days
    paths:
      - runs/nightly/
    reports:
      junit: runs/nightly/junit.xml
