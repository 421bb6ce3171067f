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

/// `name [unit]`, or the bare name where the unit is not known (`""`).
pub fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

/// The unit of a value of the run summary by its path (a study metric): `final.<column>` and
/// `initial.<column>` by the column, `t_reached`, `stats.wall_s`, and `analysis.<name>.<key>`
/// (with an index after a list key) as `docs/summary-schema.md` gives them; `""` where it
/// gives none (labels, nested records): such a column keeps its bare name.
pub fn summary_unit(path: &str, units: UnitSystem) -> &'static str {
    if let Some(c) = path.strip_prefix("final.").or_else(|| path.strip_prefix("initial.")) {
        return unit_of(c, units);
    }
    let keys: Vec<&str> = path.split('.').collect();
    match keys.as_slice() {
        ["t_reached" | "t0" | "t_end"] | ["stats", "wall_s"] => "s",
        ["analysis", "energy", "relative_residual"] => "-",
        ["analysis", "energy", _] => "J",
        ["analysis", "sampled_map", "zoh_energy", "samples"] => "-",
        ["analysis", "sampled_map", "zoh_energy", ..] => "J",
        // the last named key, past list indices and nested records (`predicted.0.omega`)
        ["analysis", _, rest @ ..] => {
            rest.iter().rev().find(|k| k.parse::<usize>().is_err()).map_or("", |k| analysis_unit(k, units))
        }
        _ => "",
    }
}

fn analysis_unit(key: &str, units: UnitSystem) -> &'static str {
    let (pos, force) = (unit_of("x", units), unit_of("friction", units));
    match key {
        "period_s" | "std_s" | "t_start" | "t_end" | "intervals" | "t" | "total_s" | "longest_s"
        | "mean_s" | "start_t" => "s",
        "x_min" | "x_max" | "amplitude" | "rest_x" | "final_x" | "rest_errors" | "simulated_x"
        | "position_amplitude" => pos,
        "velocity_amplitude" => unit_of("v", units),
        "omega" => "rad/s",
        "phase_rad" => "rad",
        "applied_force" | "friction_force" | "steady_force" => force,
        "max_real" => "1/s",
        "effective_damping" => "N*s/m",
        "cycles" | "discarded" | "count" | "samples" | "slip_onsets" | "fraction" | "spectral_radius"
        | "damping_ratio" | "eig_re" | "eig_im" | "max_abs_multiplier" | "rest_error_ratios"
        | "converged" | "stable" | "settles_within_run" | "starts_stuck" | "ends_stuck" | "iterations"
        | "evaluations" | "residual" | "period_error" | "amplitude_error" | "linear_loop_stable" => "-",
        _ => "",
    }
}

/// Is the column a small-integer code (a mode or side flag: −1, 0, 1, 2)? Such columns are
/// written as integers (CSV `1`, Parquet `Int8`).
pub fn is_code(name: &str) -> bool {
    name.contains("mode") || name == "error_side"
}

/// One line saying what a column holds (Parquet field metadata, docs).
pub fn describe(name: &str) -> &'static str {
    match name {
        "t" => "time",
        "x" => "position",
        "v" => "velocity",
        "theta" | "phi" => "angle",
        "w" => "angular velocity",
        "i" => "armature current",
        "z" => "internal friction state (bristle deflection)",
        "u" => "actuator command (force, torque or voltage) after limits",
        "friction" => "friction force (or torque) on the contact",
        "f_applied" => "applied force on the contact, friction excluded",
        "mode" => {
            "contact mode: 1 slipping forward, 0 stuck, -1 slipping backward (true stick: set-valued \
             models with the exact treatment); for smooth and dynamic models the direction of motion sgn v"
        }
        "r" => "reference",
        "integral_e" => "integral of the position error",
        "integral_ev" => "integral of the velocity error",
        "deriv_filter" => "state of the filtered derivative",
        "clamp_mode" => "anti-windup clamp: 1 clamped, 0 free",
        "error_side" => "sign of the error at the last crossing (reset integral)",
        "relay_mode" => "sliding-mode relay: 1 above the surface, -1 below, 0 sliding, 2 at the target",
        "z_hat" => "observer estimate of the internal friction state",
        "v_hat" => "observer estimate of the velocity",
        "fv_hat" | "fc_hat" => "adaptive estimate of a friction coefficient",
        "dob_xi" => "disturbance observer state",
        n if n.contains("mode") => "mode flag of an element or law",
        n if n.starts_with('z') => "internal friction state",
        _ => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn codes_are_flags_and_every_plant_column_is_described() {
        assert!(is_code("mode") && is_code("relay_mode") && is_code("error_side") && !is_code("x"));
        for c in ["t", "x", "v", "z", "u", "friction", "f_applied", "mode", "r", "integral_e"] {
            assert!(!describe(c).is_empty(), "{c}");
        }
        assert_eq!(label("x", UnitSystem::Rotary), "x [rad]");
    }

    #[test]
    fn summary_paths_carry_the_schema_units() {
        let lin = UnitSystem::Linear;
        for (path, unit) in [
            ("final.x", "m"),
            ("final.v", "m/s"),
            ("t_reached", "s"),
            ("analysis.period.period_s", "s"),
            ("analysis.period.amplitude", "m"),
            ("analysis.stuck.rest_errors.3", "m"),
            ("analysis.breakaway.friction_force", "N"),
            ("analysis.energy.friction_work", "J"),
            ("analysis.energy.relative_residual", "-"),
            ("analysis.limit_cycle.stability", ""),
            ("analysis.limit_cycle.multipliers.0.abs", ""),
            ("analysis.sampled_map.class", ""),
            ("analysis.hunting.predicted.0.position_amplitude", "m"),
            ("analysis.hunting.simulated.period_s", "s"),
            ("analysis.hunting.amplitude_error", "-"),
            ("analysis.sampled_map.zoh_energy.injected_per_sample.3", "J"),
        ] {
            assert_eq!(summary_unit(path, lin), unit, "{path}");
        }
        assert_eq!(summary_unit("analysis.period.amplitude", UnitSystem::Rotary), "rad");
        assert_eq!(with_unit("status", ""), "status");
    }
}
