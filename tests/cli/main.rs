//! End-to-end tests of `gtt`: the binary and the library together, on the
//! repository's own scripts.

#![allow(clippy::unwrap_used, missing_docs)]

mod aircraft;
mod airspeed;
mod batch;
mod c172x;
mod camera;
mod ci_examples;
mod determinism;
mod docs;
mod env;
mod estimator;
mod external_law;
mod fallback;
mod feasible;
mod fidelity;
mod flown_law;
mod fly;
mod geodesy;
mod install;
mod latency;
mod law;
mod law_map;
mod links;
mod logfile;
mod markdown;
mod model_cache;
mod names;
mod native;
mod paper_flight;
mod placement;
mod plot;
mod readme_figures;
mod recorder;
mod replay;
mod report;
mod runner;
mod scripts;
mod sensor;
mod sixdof;
mod slurm;
mod start;
mod support;
mod sweep;
mod tune;
