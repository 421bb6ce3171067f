//! Every integration test of the crate in one binary: one link instead of one per file
//! (ARCHITECTURE.md, "Tests"). Each file is a module; `common` holds the helpers.

mod anti_windup;
mod architecture;
mod asymmetric_coulomb;
mod common;
mod compensation;
mod conformance;
mod control;
mod coverage_hac;
mod critical_initial;
mod data_input;
mod describing_functions;
mod docs_keys;
mod energy;
mod energy_split;
mod experiment_api;
mod frf;
mod friction_closed_form;
mod friction_conformance;
mod fuzz_corpus;
mod hunting;
mod hybrid_robustness;
mod identification_suite;
mod identify_prescribed;
mod identify_recipe;
mod identify_simulated;
mod identify_static;
mod jacobians;
mod limit_cycle;
mod lm_jumps;
mod lugre_rig;
mod mat_data;
mod no_graze;
mod observer_rest;
#[cfg(feature = "parquet")]
mod parquet_data;
#[cfg(feature = "parquet")]
mod parquet_out;
mod peak_map;
mod prandtl;
mod reset_integral;
mod sampled_map;
mod sampled_map_asymmetric;
mod sampled_map_kernel;
mod sliding_mode;
mod sliding_stability;
mod solver_order;
mod step_grid;
mod stick_slip_exact;
mod stuck;
mod system_parts;
mod zeno;
