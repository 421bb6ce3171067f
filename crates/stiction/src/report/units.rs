//! Units of the recorded columns, for axis labels and the JSON summary.

/// Unit of a column by its name; `rotary` switches forces to torques and positions to angles
/// for the models' generic coordinate.
pub fn unit_of(name: &str, rotary: bool) -> &'static str {
    let (pos, vel, force) = if rotary { ("rad", "rad/s", "N*m") } else { ("m", "m/s", "N") };
    match name {
        "t" => "s",
        "x" => pos,
        "v" => vel,
        "theta" => "rad",
        "w" => "rad/s",
        "u" | "friction" | "f_applied" | "dahl_force" => force,
        "mode" => "-",
        n if n.contains("mode") => "-",
        n if n == "z" || n.contains("_z") => pos,
        _ => "-",
    }
}

/// `name [unit]`.
pub fn label(name: &str, rotary: bool) -> String {
    format!("{name} [{}]", unit_of(name, rotary))
}
