//! One number as a CSV cell, the same way in every table the report writes (runs, charts,
//! studies, frequency responses).

/// One CSV cell: an integral value of an `integer` column (a mode code, a count) as an
/// integer, anything else in the shortest form that reads back to the same `f64`.
pub(crate) fn format_cell(v: f64, integer: bool) -> String {
    let mut s = String::new();
    push_cell(&mut s, v, integer);
    s
}

/// [`format_cell`] appended to `out`. Finite values by Ryū (the `ryu` crate, already a
/// dependency of serde_json: shortest round-trip digits, `0.25`, `1e-7`, `1.0`), about 3x
/// faster than `{:e}` and without an allocation per cell; NaN as `NaN`, infinities as
/// `inf`/`-inf` (what `{:e}` wrote and our readers and pandas parse).
pub(crate) fn push_cell(out: &mut String, v: f64, integer: bool) {
    if integer && v.fract() == 0.0 && v.abs() < 1e15 {
        use std::fmt::Write as _;
        let _ = write!(out, "{}", v as i64);
    } else if v.is_finite() {
        out.push_str(ryu::Buffer::new().format_finite(v));
    } else if v.is_nan() {
        out.push_str("NaN");
    } else {
        out.push_str(if v > 0.0 { "inf" } else { "-inf" });
    }
}
