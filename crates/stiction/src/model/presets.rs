//! Ready-made systems from the seed documents, shared by examples, benches and tests.

use super::friction::LuGre;
use super::input::Input;
use super::plant::StickSlipRig;
use super::stick_slip::Treatment;
use super::system::FrictionSystem;

/// The stick-slip rig of Canudas de Wit et al. (1995), Figs. 5-6: unit mass, spring
/// `k = 2 N/m` pulled at `0.1 m/s`, LuGre friction with the Table I parameters. State
/// `[x, v, z]`, start at rest with `z = 0`.
pub fn lugre_stick_slip_rig() -> FrictionSystem {
    FrictionSystem::new(
        Box::new(StickSlipRig::paper()),
        Box::new(LuGre::table1()),
        Treatment::Exact,
        Input::Constant(0.0),
    )
}
