//! Axis ticks that read: positions at 1-2-5 steps (or at decades on a logarithmic axis) and
//! labels written to the precision the step needs, in plain notation for moderate magnitudes
//! and scientific notation (`1.5e-5`) beyond, `0` for zero (never `-0.0`, never the same
//! label twice). Plotters' default labels print every f64 with one fixed rule: a bristle
//! state of 1e-5 m got the label `0.00001` three times over.

/// Tick positions (in plotted coordinates: log10 of the value on a logarithmic axis) and
/// their labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Positions.
    pub at: Vec<f64>,
    /// Labels, one per position.
    pub labels: Vec<String>,
}

impl Ticks {
    /// Ticks of an axis over `[lo, hi]` (plotted coordinates), about `n` of them.
    pub fn new(lo: f64, hi: f64, n: usize, log: bool) -> Ticks {
        if log {
            decades(lo, hi, n)
        } else {
            linear(lo, hi, n)
        }
    }
    /// The label at plotted position `v` (the nearest tick's).
    pub fn label(&self, v: f64) -> String {
        self.at
            .iter()
            .zip(&self.labels)
            .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
            .map_or_else(String::new, |(_, l)| l.clone())
    }
}

/// A plotters axis over `[lo, hi]` (plotted coordinates) whose key points and labels are
/// [`Ticks`]' (plotters' own f64 axis formats every label with one fixed rule, and binding key
/// points to it drops its formatter).
#[derive(Debug, Clone)]
pub struct Axis {
    lo: f64,
    hi: f64,
    ticks: Ticks,
}

impl Axis {
    /// An axis over `[lo, hi]` with about `n` ticks.
    pub fn new(lo: f64, hi: f64, n: usize, log: bool) -> Axis {
        Axis { lo, hi, ticks: Ticks::new(lo, hi, n, log) }
    }
}

impl plotters::coord::ranged1d::Ranged for Axis {
    type FormatOption = plotters::coord::ranged1d::NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        if self.hi == self.lo {
            return (limit.0 + limit.1) / 2;
        }
        let f = ((v - self.lo) / (self.hi - self.lo)).clamp(-1e3, 1e3);
        limit.0 + (f * f64::from(limit.1 - limit.0)).round() as i32
    }
    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.at.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

impl plotters::coord::ranged1d::ValueFormatter<f64> for Axis {
    fn format_ext(&self, v: &f64) -> String {
        self.ticks.label(*v)
    }
}

/// The 1-2-5 step for about `n` intervals over `span` (> 0): `(step, decimal exponent)`.
fn nice_step(span: f64, n: usize) -> (f64, i32) {
    let raw = span / n.max(1) as f64;
    let d = raw.log10().floor() as i32;
    let base = 10f64.powi(d);
    let m = [1.0, 2.0, 5.0, 10.0].into_iter().find(|m| m * base >= raw * (1.0 - 1e-9)).unwrap_or(10.0);
    if m == 10.0 {
        (10.0 * base, d + 1)
    } else {
        (m * base, d)
    }
}

/// Linear ticks at multiples of a 1-2-5 step within `[lo, hi]`.
pub fn linear(lo: f64, hi: f64, n: usize) -> Ticks {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if !(lo.is_finite() && hi.is_finite()) || hi - lo <= 0.0 {
        let v = if lo.is_finite() { lo } else { 0.0 };
        return Ticks { at: vec![v], labels: vec![format_value(v, v.abs().max(1e-300))] };
    }
    let (step, _) = nice_step(hi - lo, n);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let at: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
    // one notation for the whole axis, by its largest label
    let mag = at.iter().fold(0f64, |m, v| m.max(v.abs()));
    let labels = at.iter().map(|&v| format_tick(v, step, mag)).collect();
    Ticks { at, labels }
}

/// A value written to the precision `step` resolves: plain for magnitudes in [1e-3, 1e5),
/// scientific beyond; zero (within a millionth of the step) as `0`.
pub fn format_value(v: f64, step: f64) -> String {
    format_tick(v, step, v.abs())
}

/// [`format_value`] with the notation chosen by `mag`, the largest magnitude on the axis
/// (so that `5e-4` and `0.0010` do not share an axis).
pub fn format_tick(v: f64, step: f64, mag: f64) -> String {
    if v.abs() < step.abs() * 1e-6 {
        return "0".into();
    }
    let d = step.abs().log10().floor() as i32;
    let e = mag.abs().log10().floor() as i32;
    // a step of 2.5 or 0.25 needs one digit more than its decade
    let m = step.abs() / 10f64.powi(d);
    let extra = i32::from((m.round() - m).abs() > 1e-9);
    if (-3..5).contains(&e) {
        let decimals = (-d + extra).clamp(0, 12) as usize;
        format!("{v:.decimals$}")
    } else {
        let own = v.abs().log10().floor() as i32;
        let digits = (own - d + extra).clamp(0, 12) as usize;
        format!("{v:.digits$e}")
    }
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10³`, `10⁻⁵`: a decade written as a power.
pub fn power_of_ten(k: i32) -> String {
    let mut s = String::from("10");
    if k < 0 {
        s.push('⁻');
    }
    s.extend(k.unsigned_abs().to_string().bytes().map(|b| SUPERSCRIPT[usize::from(b - b'0')]));
    s
}

/// Ticks of a logarithmic axis, `lo`, `hi` in log10 units: at decades (every second or
/// third one on long axes) labelled `10ᵏ`; an axis spanning fewer than three decade ticks
/// gets 1-2-5 values (1, 2, 5, 10, 20, 50, …), labelled as numbers.
pub fn decades(lo: f64, hi: f64, n: usize) -> Ticks {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if !(lo.is_finite() && hi.is_finite()) {
        return linear(lo, hi, n);
    }
    let (first, last) = ((lo - 1e-9).ceil() as i32, (hi + 1e-9).floor() as i32);
    // two decade ticks or more: decades; fewer (an axis of 1..50 has only 10^0 and 10^1)
    // read better with the 1-2-5 values between them
    if last - first >= 2 {
        let every = ((last - first) as usize).div_ceil(n.max(1)).max(1) as i32;
        let at: Vec<f64> = (first..=last).filter(|k| (k - first) % every == 0).map(f64::from).collect();
        let labels = at.iter().map(|&k| power_of_ten(k as i32)).collect();
        return Ticks { at, labels };
    }
    // within about one decade: 1, 2, 5 (or every integer) times the decade
    let mut at = Vec::new();
    let mut labels = Vec::new();
    for k in (lo.floor() as i32)..=(hi.ceil() as i32) {
        let base = 10f64.powi(k);
        for m in 1..10 {
            let v = f64::from(m) * base;
            let p = v.log10();
            if p >= lo - 1e-12
                && p <= hi + 1e-12
                && (hi - lo < 0.5 || [1, 2, 5].contains(&m))
                && !at.contains(&p)
            {
                at.push(p);
                labels.push(format_value(v, base));
            }
        }
    }
    if at.len() < 2 {
        // a sliver of a decade: linear ticks in the values, placed at their logarithms
        let t = linear(10f64.powf(lo), 10f64.powf(hi), n);
        return Ticks { at: t.at.iter().map(|v| v.log10()).collect(), labels: t.labels };
    }
    Ticks { at, labels }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distinct(t: &Ticks) -> bool {
        let mut l = t.labels.clone();
        l.sort();
        l.dedup();
        l.len() == t.labels.len()
    }

    #[test]
    fn small_magnitudes_get_scientific_labels_that_differ() {
        // the bristle state of the LuGre rig: a few 1e-5 m
        let t = linear(-2.2e-5, 3.1e-5, 8);
        assert!(distinct(&t), "{:?}", t.labels);
        assert!(t.labels.contains(&"0".to_string()), "{:?}", t.labels);
        assert!(t.labels.iter().all(|l| l == "0" || l.contains('e')), "{:?}", t.labels);
        assert!(
            t.labels.contains(&"1.0e-5".to_string()) || t.labels.contains(&"1e-5".to_string()),
            "{:?}",
            t.labels
        );
    }

    #[test]
    fn zero_is_never_negative_and_steps_set_the_decimals() {
        let t = linear(-1.05, 1.05, 8);
        assert!(!t
            .labels
            .iter()
            .any(|l| l.starts_with("-0") && l.trim_start_matches(['-', '0', '.']).is_empty()));
        assert!(t.labels.contains(&"0".to_string()));
        assert!(
            t.labels.contains(&"-1.0".to_string()) || t.labels.contains(&"-1.00".to_string()),
            "{:?}",
            t.labels
        );
        assert!(distinct(&t));
        let big = linear(0.0, 2.0e6, 5);
        assert!(big.labels.iter().any(|l| l == "1e6" || l == "1.0e6"), "{:?}", big.labels);
        let plain = linear(0.0, 100.0, 5);
        assert_eq!(plain.labels, vec!["0", "20", "40", "60", "80", "100"]);
    }

    #[test]
    fn log_axes_tick_at_decades_written_as_powers() {
        let t = decades(-2.3, 1.7, 8);
        assert_eq!(t.at, vec![-2.0, -1.0, 0.0, 1.0]);
        assert_eq!(t.labels, vec!["10⁻²", "10⁻¹", "10⁰", "10¹"]);
        // twelve decades, about six ticks: every second decade
        let long = decades(-6.0, 6.0, 6);
        assert_eq!(long.at.len(), 7);
        // 1 to 50: 1, 2, 5, 10, 20, 50 (two decade ticks alone would say little)
        let few = decades(0.0, 50f64.log10(), 8);
        assert_eq!(few.labels, ["1", "2", "5", "10", "20", "50"]);
        // within one decade: 1-2-5 values as numbers
        let short = decades(0.1, 0.9, 8);
        assert_eq!(short.labels, vec!["2", "5"]);
        assert!(distinct(&short));
    }

    #[test]
    fn one_axis_one_notation() {
        let t = linear(5e-4, 2.5e-3, 5);
        assert!(t.labels.iter().all(|l| !l.contains('e')), "{:?}", t.labels);
        let s = linear(0.0, 4e-5, 4);
        assert!(s.labels.iter().all(|l| l == "0" || l.contains('e')), "{:?}", s.labels);
    }

    #[test]
    fn powers_of_ten_use_superscripts() {
        assert_eq!(power_of_ten(-12), "10⁻¹²");
        assert_eq!(power_of_ten(3), "10³");
    }
}
