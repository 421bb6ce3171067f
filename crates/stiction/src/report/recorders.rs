//! Recorders used by experiment runs: CSV streamed to disk (bounded memory), a decimating
//! buffer for plots, an event log, a progress bar, and a tee over several of them.

pub use crate::sim::Tee;
use crate::sim::{Event, Flow, Recorder};
use std::io::Write;

/// Streams every sample as a CSV row (`t`, states, outputs) through a buffered writer.
pub struct CsvRecorder<W: Write> {
    w: csv::Writer<W>,
    row: Vec<String>,
    /// First I/O error, if any (the run is stopped on it).
    pub error: Option<std::io::Error>,
}

impl<W: Write> CsvRecorder<W> {
    /// Write to `w`.
    pub fn new(w: W) -> Self {
        CsvRecorder { w: csv::Writer::from_writer(w), row: Vec::new(), error: None }
    }
    /// Flush and report the first error.
    pub fn finish(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.w.flush()
    }
}

impl<W: Write> Recorder for CsvRecorder<W> {
    fn begin(&mut self, s: &[String], o: &[String]) {
        let head: Vec<&str> = std::iter::once("t")
            .chain(s.iter().map(String::as_str))
            .chain(o.iter().map(String::as_str))
            .collect();
        if let Err(e) = self.w.write_record(&head) {
            self.error = Some(e.into());
        }
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        self.row.clear();
        self.row.extend(
            std::iter::once(t).chain(x.iter().copied()).chain(y.iter().copied()).map(|v| format!("{v:e}")),
        );
        match self.w.write_record(&self.row) {
            Ok(()) => Flow::Continue,
            Err(e) => {
                self.error = Some(e.into());
                Flow::Stop
            }
        }
    }
}

/// Keeps at most `capacity` samples for plotting: when full, every other sample is dropped
/// and the stride doubles, so a 10^8-step run still plots from bounded memory.
pub struct PlotBuffer {
    /// Column names: `t`, states, outputs.
    pub names: Vec<String>,
    /// Columns.
    pub columns: Vec<Vec<f64>>,
    capacity: usize,
    stride: u64,
    seen: u64,
}

impl PlotBuffer {
    /// A buffer of at most `capacity` samples.
    pub fn new(capacity: usize) -> Self {
        PlotBuffer { names: Vec::new(), columns: Vec::new(), capacity: capacity.max(16), stride: 1, seen: 0 }
    }
    /// Column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }
}

impl Recorder for PlotBuffer {
    fn begin(&mut self, s: &[String], o: &[String]) {
        self.names =
            std::iter::once("t".to_string()).chain(s.iter().cloned()).chain(o.iter().cloned()).collect();
        self.columns = vec![Vec::new(); self.names.len()];
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        self.seen += 1;
        if (self.seen - 1) % self.stride != 0 {
            return Flow::Continue;
        }
        for (c, v) in
            self.columns.iter_mut().zip(std::iter::once(t).chain(x.iter().copied()).chain(y.iter().copied()))
        {
            c.push(v);
        }
        if self.columns[0].len() >= self.capacity {
            for c in &mut self.columns {
                let kept: Vec<f64> = c.iter().copied().step_by(2).collect();
                *c = kept;
            }
            self.stride *= 2;
        }
        Flow::Continue
    }
}

/// How a long run reports its progress.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ProgressMode {
    /// Nothing (`--quiet`, tests).
    #[default]
    Off,
    /// A bar on a terminal, drawn once a run has taken about a second.
    Bar,
    /// Off a terminal (a log, CI): one line on stderr every so many seconds
    /// ([`LINE_EVERY_S`] from the CLI).
    Lines(f64),
}

/// Seconds between progress lines off a terminal (the CLI's default).
pub const LINE_EVERY_S: f64 = 5.0;

/// Progress over simulated time: a bar on a terminal, or lines in a log.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    lines: Option<f64>,
    label: String,
    started: std::time::Instant,
    shown: bool,
    last_line: f64,
    t0: f64,
    span: f64,
}

impl Progress {
    /// Progress over `[t0, t_end]`.
    pub fn new(label: &str, t0: f64, t_end: f64, mode: ProgressMode) -> Self {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let b =
                indicatif::ProgressBar::with_draw_target(Some(1000), indicatif::ProgressDrawTarget::hidden());
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{msg} [{bar:40}] {percent}% ({elapsed} / ~{duration})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_message(label.to_string());
            b
        });
        Progress {
            bar,
            lines: match mode {
                ProgressMode::Lines(every) => Some(every),
                _ => None,
            },
            label: label.to_string(),
            started: std::time::Instant::now(),
            shown: false,
            last_line: 0.0,
            t0,
            span: (t_end - t0).max(f64::MIN_POSITIVE),
        }
    }
    fn update(&mut self, t: f64) {
        let frac = ((t - self.t0) / self.span).clamp(0.0, 1.0);
        if let Some(every) = self.lines {
            let el = self.started.elapsed().as_secs_f64();
            if el - self.last_line >= every {
                self.last_line = el;
                let eta = if frac > 0.0 { el * (1.0 - frac) / frac } else { f64::NAN };
                eprintln!(
                    "{}: t = {t:.6e} s of {:.6e} ({:.1} %), {el:.1} s elapsed, about {eta:.0} s left",
                    self.label,
                    self.t0 + self.span,
                    100.0 * frac
                );
            }
        }
        let Some(b) = &self.bar else { return };
        if !self.shown && self.started.elapsed().as_secs_f64() > 1.0 {
            b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown = true;
        }
        b.set_position((frac * 1000.0) as u64);
    }
    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Recorder for Progress {
    fn sample(&mut self, t: f64, _x: &[f64], _y: &[f64]) -> Flow {
        self.update(t);
        Flow::Continue
    }
    fn event(&mut self, e: &Event) -> Flow {
        self.update(e.t);
        Flow::Continue
    }
}

/// Run `run` with a progress bar over `total` points and an ETA (sweeps of charts and
/// studies): `run` gets the tick to call once a point. No bar when not `enabled` (`--quiet`,
/// or not a terminal).
pub fn with_count_bar<T>(
    label: &str,
    total: u64,
    enabled: bool,
    run: impl FnOnce(&(dyn Fn() + Sync)) -> T,
) -> T {
    let bar = count_bar(label, total, enabled);
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let out = run(&tick);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    out
}

fn count_bar(label: &str, total: u64, enabled: bool) -> Option<indicatif::ProgressBar> {
    enabled.then(|| {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(label.to_string());
        b
    })
}
