//! The commented starter experiment written by `stiction new NAME`.

/// Starter experiment text for `name`.
pub fn text(name: &str) -> String {
    format!(
        r#"# {name}: a starter experiment for `stiction run {name}.toml`.
# Every section but [experiment], [plant] and [friction] is optional.
# Units: SI (N, m, s; N*m, rad for rotary axes).

[experiment]
name = "{name}"
description = "Mass on a spring with Stribeck friction: stick-slip decay to rest."
t_end = 10.0          # end time [s]

[plant]
type = "mass"         # mass | stick_slip_rig | first_order_drive | kinematic
m = 1.0               # mass [kg]
k = 2.0               # spring to ground [N/m]

[friction]
model = "stribeck"    # `stiction models` lists all models and their parameters
fc = 1.0              # kinetic level [N]
fs = 1.5              # static (break-away) level [N]
vs = 0.001            # Stribeck velocity [m/s]
sigma2 = 0.4          # viscous coefficient [N*s/m]

[treatment]
type = "exact"        # exact (true stick) | tanh (eps) | karnopp (dv) | sign (naive)

[input]
type = "constant"     # constant | step | ramp | sine | pwl
value = 0.0           # applied force [N]

[initial]
x = 1.0               # position [m]
v = 0.0               # velocity [m/s]

[solver]
method = "ros34pw2"   # euler | heun | rk4 (fixed step h) | bs3 | dp5 | ros34pw2 (stiff) | rodasp (stiff, order 4) | rodas5p (stiff, order 5)
rtol = 1e-8
atol = 1e-10

[output]
interval = 0.01       # output interval [s]; omit to record every step
formats = ["csv", "json"]
plots = ["png"]
"#
    )
}
