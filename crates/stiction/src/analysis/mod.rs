//! Analyses on top of the simulator: exact level crossings, stick-slip periods.

pub mod crossings;
pub mod period;
