//! Chart files: a two-parameter grid over the sampled-data drive, evaluated per point
//! (frictionless stability, or the dry-friction outcome from `x(0) = x0`).
//!
//! ```toml
//! [chart]
//! name = "ts_kp_friction"
//! kind = "friction"            # "linear" | "friction"
//! [drive]                      # values of the parameters not on the grid
//! m = 1.0                      # [kg]
//! c = 0.1                      # [N*s/m]
//! f = 0.05                     # dry friction [N]
//! kp = 10.0                    # [N/m]
//! ts = 0.05                    # [s]
//! f_neg = 0.03                 # optional: backward level [N] (asymmetric Coulomb)
//! [grid]                       # params: ts kp kd c f f_neg m theta P x0 v0 (theta = c ts/m, P = kp m/c^2)
//! x = { param = "ts", from = 0.001, to = 0.1, n = 100 }
//! y = { param = "kp", from = 0.1, to = 50, n = 100, log = true }
//! [classify]
//! x0 = 0.1
//! ```

use super::error::{did_you_mean, SpecError};
use crate::analysis::sampled_map::SampledDrive;
use crate::analysis::sweep::Axis;
use serde::Deserialize;

/// Most points of one chart, 2^26 (8192²): rows are streamed to disk, so the bound is the
/// heat map's single-precision value per point (268 MB at the limit).
pub const MAX_CHART_POINTS: usize = 1 << 26;

/// A chart file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartSpec {
    /// Name and kind.
    pub chart: ChartHead,
    /// Fixed drive parameters.
    pub drive: DriveSpec,
    /// The two axes.
    pub grid: GridSpec,
    /// Settings of the friction classification.
    #[serde(default)]
    pub classify: ClassifySpec,
    /// Plot formats.
    #[serde(default)]
    pub output: ChartOutput,
}

/// `[chart]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartHead {
    /// Name (file stem).
    pub name: String,
    /// `linear` or `friction`.
    pub kind: ChartKind,
    /// What it shows.
    #[serde(default)]
    pub description: String,
    /// Where it comes from.
    #[serde(default)]
    pub source: String,
}

/// What a chart evaluates at each point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ChartKind {
    /// Spectral radius of the frictionless one-step matrix.
    Linear,
    /// The dry-friction outcome from `x(0) = x0`.
    Friction,
}

fn one() -> f64 {
    1.0
}

/// `[drive]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Mass [kg].
    #[serde(default = "one")]
    pub m: f64,
    /// Viscous damping [N·s/m].
    #[serde(default)]
    pub c: f64,
    /// Dry friction [N] (the forward level `F⁺` when `f_neg` is given).
    #[serde(default)]
    pub f: f64,
    /// Dry friction for backward sliding `F⁻` [N] (asymmetric Coulomb); absent: `f`.
    #[serde(default)]
    pub f_neg: Option<f64>,
    /// Proportional gain [N/m].
    #[serde(default = "one")]
    pub kp: f64,
    /// Derivative gain [N·s/m].
    #[serde(default)]
    pub kd: f64,
    /// Sample period [s].
    #[serde(default = "ts_default")]
    pub ts: f64,
    /// Delay [samples] (0 or 1).
    #[serde(default)]
    pub delay: u8,
}

fn ts_default() -> f64 {
    0.01
}

/// `[grid]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Horizontal axis.
    pub x: AxisSpec,
    /// Vertical axis.
    pub y: AxisSpec,
}

/// One axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Parameter: `ts`, `kp`, `kd`, `c`, `f`, `f_neg`, `m`, `theta`, `P`, `x0` or `v0` (the
    /// initial amplitude and velocity of a `friction` chart).
    pub param: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub n: usize,
    /// Geometric spacing.
    #[serde(default)]
    pub log: bool,
}

/// `[classify]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassifySpec {
    /// Initial amplitude `x0` [m].
    #[serde(default = "x0_default")]
    pub x0: f64,
    /// Initial velocity `v0` [m/s] (0: start at rest).
    #[serde(default)]
    pub v0: f64,
    /// Sample budget per point.
    #[serde(default = "samples_default")]
    pub samples: usize,
    /// Divergence when `|x| > blowup·x0`.
    #[serde(default = "blowup_default")]
    pub blowup: f64,
    /// Also bisect the critical initial amplitude per point, up to `critical_hi` [m].
    #[serde(default)]
    pub critical: bool,
    /// Upper end of the bisection bracket [m].
    #[serde(default = "hi_default")]
    pub critical_hi: f64,
}

fn x0_default() -> f64 {
    0.1
}
fn samples_default() -> usize {
    5000
}
fn blowup_default() -> f64 {
    100.0
}
fn hi_default() -> f64 {
    10.0
}

impl Default for ClassifySpec {
    fn default() -> Self {
        ClassifySpec {
            x0: x0_default(),
            v0: 0.0,
            samples: samples_default(),
            blowup: blowup_default(),
            critical: false,
            critical_hi: hi_default(),
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartOutput {
    /// Plot formats: `png`, `svg`.
    #[serde(default)]
    pub plots: Vec<super::spec::PlotFormat>,
    /// Extra data formats besides CSV: `parquet`.
    #[serde(default)]
    pub formats: Vec<super::spec::DataFormat>,
}

const PARAMS: [&str; 11] = ["ts", "kp", "kd", "c", "f", "f_neg", "m", "theta", "P", "x0", "v0"];

/// The unit of a chart parameter or result column (`-`: dimensionless or a count/code).
pub fn unit(name: &str) -> &'static str {
    match name {
        "ts" => "s",
        "kp" => "N/m",
        "kd" | "c" | "effective_damping" => "N*s/m",
        "f" | "f_neg" => "N",
        "m" => "kg",
        // the rest position or the bounded amplitude, and the critical initial amplitude
        "x0" | "final" | "critical_amplitude" => "m",
        "v0" => "m/s",
        _ => "-",
    }
}

/// A validated chart, ready to evaluate.
#[derive(Debug, Clone)]
pub struct Chart {
    /// The spec.
    pub spec: ChartSpec,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Friction classification (else linear stability only).
    pub friction: bool,
    /// FNV-1a hash of the chart file's text: shards of another chart are refused by `merge`.
    pub hash: String,
}

fn axis(path: &str, a: &AxisSpec) -> Result<Axis, SpecError> {
    if !PARAMS.contains(&a.param.as_str()) {
        return Err(SpecError::at(
            format!("{path}.param"),
            format!(
                "unknown parameter `{}`; allowed: {}{}",
                a.param,
                PARAMS.join(", "),
                did_you_mean(&a.param, PARAMS)
            ),
        ));
    }
    let ok = a.from.is_finite() && a.to.is_finite() && (!a.log || (a.from > 0.0 && a.to > 0.0));
    if !ok {
        return Err(SpecError::at(
            path,
            format!("range {}..{} must be finite (and positive for log)", a.from, a.to),
        ));
    }
    if a.n == 0 || a.n > 10_000 {
        return Err(SpecError::at(
            format!("{path}.n"),
            format!("value {} is out of range: allowed [1, 10000]", a.n),
        ));
    }
    Ok(Axis::new(&a.param, a.from, a.to, a.n, a.log))
}

impl Chart {
    /// Parse and validate a chart file.
    pub fn parse(src: &str) -> Result<Chart, SpecError> {
        let spec: ChartSpec = toml::from_str(src).map_err(|e| {
            let line = e.span().map(|s| super::byte_to_line(src, s.start));
            let msg = super::error::toml_message(src, &e);
            SpecError::at(
                "",
                match line {
                    Some(l) => format!("error at line {l}: {msg}"),
                    None => msg,
                },
            )
        })?;
        let friction = spec.chart.kind == ChartKind::Friction;
        super::error::check_stem("chart.name", &spec.chart.name).map_err(|e| e.locate(Some(src)))?;
        let x = axis("grid.x", &spec.grid.x).map_err(|e| e.locate(Some(src)))?;
        let y = axis("grid.y", &spec.grid.y).map_err(|e| e.locate(Some(src)))?;
        if x.values.len() * y.values.len() > MAX_CHART_POINTS {
            return Err(SpecError::at("grid", format!("{} x {} points: allowed at most 2^26 = 67108864 per chart (8192 x 8192; use shards of it or several charts)", x.values.len(), y.values.len())).locate(Some(src)));
        }
        let hash = crate::core::seeded::fnv1a(&[src.as_bytes()]);
        let chart = Chart { spec, x, y, friction, hash };
        // every grid corner must give a valid drive
        for (px, py) in [(0, 0), (chart.x.values.len() - 1, chart.y.values.len() - 1)] {
            chart
                .drive(chart.x.values[px], chart.y.values[py])
                .validate()
                .map_err(|e| SpecError::at("drive", e.to_string()).locate(Some(src)))?;
        }
        if chart.spec.output.formats.contains(&super::spec::DataFormat::Json) {
            return Err(SpecError::at("output.formats", "unknown format `json`; allowed: csv, parquet")
                .locate(Some(src)));
        }
        super::spec::check_parquet("output.formats", &chart.spec.output.formats)
            .map_err(|e| e.locate(Some(src)))?;
        let c = &chart.spec.classify;
        let on_axis = [&chart.x, &chart.y].into_iter().find(|a| a.name == "x0");
        let start_axis = [&chart.x, &chart.y].into_iter().any(|a| a.name == "x0" || a.name == "v0");
        if start_axis && !chart.friction {
            return Err(SpecError::at(
                "grid",
                "an `x0` or `v0` axis needs kind = \"friction\" (linear charts do not start anywhere)",
            )
            .locate(Some(src)));
        }
        if !c.v0.is_finite() {
            return Err(SpecError::at("classify.v0", format!("value {} is not a finite number", c.v0))
                .locate(Some(src)));
        }
        let x0s = on_axis.map_or(vec![c.x0], |a| a.values.clone());
        let (lo, hi) = x0s.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
        if !(lo.is_finite() && lo > 0.0 && c.blowup > 1.0 && c.samples > 0 && c.critical_hi > hi) {
            return Err(SpecError::at(
                "classify",
                "need x0 > 0 (every x0 of the axis), blowup > 1, samples > 0, critical_hi > x0",
            )
            .locate(Some(src)));
        }
        Ok(chart)
    }

    /// The drive at grid values `(x, y)`.
    pub fn drive(&self, x: f64, y: f64) -> SampledDrive {
        let s = &self.spec.drive;
        let mut d = SampledDrive {
            m: s.m,
            c: s.c,
            f: s.f,
            f_neg: s.f_neg,
            kp: s.kp,
            kd: s.kd,
            ts: s.ts,
            delay: s.delay,
        };
        let mut dimless = Vec::new();
        for (name, v) in [(&self.x.name, x), (&self.y.name, y)] {
            match name.as_str() {
                "ts" => d.ts = v,
                "kp" => d.kp = v,
                "kd" => d.kd = v,
                "c" => d.c = v,
                "f" => d.f = v,
                "f_neg" => d.f_neg = Some(v),
                "m" => d.m = v,
                "x0" | "v0" => {}
                _ => dimless.push((name.clone(), v)),
            }
        }
        for (name, v) in dimless {
            if name == "theta" {
                d.ts = v * d.m / d.c;
            } else {
                d.kp = v * d.c * d.c / d.m;
            }
        }
        d
    }

    /// The initial velocity at grid values `(x, y)`: an axis, or `classify.v0`.
    pub fn v0(&self, x: f64, y: f64) -> f64 {
        self.on_axis("v0", (x, y)).unwrap_or(self.spec.classify.v0)
    }

    /// The initial amplitude at grid values `(x, y)`: an axis, or `classify.x0`.
    pub fn x0(&self, x: f64, y: f64) -> f64 {
        self.on_axis("x0", (x, y)).unwrap_or(self.spec.classify.x0)
    }

    /// The grid value of parameter `name` at `(x, y)`, if it is an axis.
    fn on_axis(&self, name: &str, (x, y): (f64, f64)) -> Option<f64> {
        if self.x.name == name {
            Some(x)
        } else {
            (self.y.name == name).then_some(y)
        }
    }

    /// Whether `ts` and `kp` get columns of their own (they are not both axes already).
    pub(super) fn derived(&self) -> [bool; 2] {
        let axes = [self.x.name.as_str(), self.y.name.as_str()];
        [!axes.contains(&"ts"), !axes.contains(&"kp")]
    }

    /// The CSV header: `index`, then each column with its unit, `ts [s]`, `class [-]` (the
    /// Parquet file keeps the bare [`columns`](Self::columns) and the unit as field metadata).
    pub fn header(&self) -> Vec<String> {
        let columns = self.columns();
        let head = columns[1..].iter().map(|c| format!("{c} [{}]", unit(c)));
        std::iter::once(columns[0].clone()).chain(head).collect()
    }

    /// Column names of one result row.
    pub fn columns(&self) -> Vec<String> {
        let [ts, kp] = self.derived();
        let mut c = vec!["index".to_string(), self.x.name.clone(), self.y.name.clone()];
        if ts {
            c.push("ts".into());
        }
        if kp {
            c.push("kp".into());
        }
        c.extend(
            ["spectral_radius", "damping_ratio", "eig_re", "eig_im", "effective_damping"].map(String::from),
        );
        if self.friction {
            c.extend(
                ["class", "samples", "final", "critical_amplitude", "concave_envelope"].map(String::from),
            );
        }
        c
    }
}
