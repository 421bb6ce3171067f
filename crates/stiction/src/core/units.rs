//! Units of the recorded columns, for axis labels and the JSON summary.

/// Which units the generic coordinate and the actuator use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitSystem {
    /// Translation: m, m/s, N.
    #[default]
    Linear,
    /// Rotation with a torque input: rad, rad/s, N·m.
    Rotary,
    /// Rotation with a voltage input (DC motor): rad, rad/s, N·m friction, V input.
    Motor,
}

/// Unit of a column by its name.
pub fn unit_of(name: &str, units: UnitSystem) -> &'static str {
    let rot = units != UnitSystem::Linear;
    let (pos, vel, force) = if rot { ("rad", "rad/s", "N*m") } else { ("m", "m/s", "N") };
    match name {
        "t" => "s",
        "x" | "r" => pos,
        "v" => vel,
        "theta" | "phi" => "rad",
        "w" => "rad/s",
        "i" => "A",
        "u" if units == UnitSystem::Motor => "V",
        "u" | "friction" | "f_applied" | "dahl_force" => force,
        "integral_e" if rot => "rad*s",
        "integral_e" => "m*s",
        "integral_ev" | "deriv_filter" => pos,
        "fv_hat" | "fc_hat" | "dob_xi" => force,
        "v_hat" => vel,
        "mode" | "error_side" => "-",
        n if n.contains("mode") => "-",
        n if n == "z" || n == "z_hat" || n.contains("_z") => pos,
        _ => "-",
    }
}

/// `name [unit]`.
pub fn label(name: &str, units: UnitSystem) -> String {
    format!("{name} [{}]", unit_of(name, units))
}
