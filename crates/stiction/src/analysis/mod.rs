//! Analyses: exact level crossings, stick-slip periods, the exact sampled-data map with dry
//! friction and its stability.

pub mod crossings;
pub mod describing;
pub mod frf;
pub mod hunting;
pub mod nonlinearity_df;
pub mod peak_map;
pub mod period;
pub mod sampled_energy;
pub mod sampled_friction;
pub mod sampled_map;
pub mod sampled_stability;
pub mod shooting;
pub mod sweep;
