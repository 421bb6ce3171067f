//! Recorders used by experiment runs: CSV streamed to disk (bounded memory), a decimating
//! buffer for plots, an event log, a progress bar, and a tee over several of them.

pub use super::csv_out::CsvRecorder;
pub use crate::sim::Tee;
use crate::sim::{Event, Flow, Recorder};

/// Keeps the samples a plot needs from bounded memory: the span `[t0, t1]` is cut into
/// `buckets` equal time slots (several per pixel column of a 1000-px figure), and of the samples
/// in a slot it keeps the first, the last, and for every column the one where it is smallest
/// and the one where it is largest (in time order). A long run's extremes stay in the picture
/// — keeping every n-th sample showed the LuGre rig's friction minimum of 0.72 N as ~0.8 N —
/// and the last sample (t_end) is always kept. Call [`PlotBuffer::finish`] after the run.
pub struct PlotBuffer {
    /// Column names: `t`, states, outputs.
    pub names: Vec<String>,
    /// Columns.
    pub columns: Vec<Vec<f64>>,
    t0: f64,
    t1: f64,
    buckets: usize,
    slot: Slot,
}

/// The kept rows of the current time slot: first, last, and per column the minimum and
/// maximum, each with its sequence number. Flat and reused from slot to slot: a row is copied
/// into its place, never allocated (a `Vec` per sample and per new extreme was 15 % of a whole
/// `stiction run` with figures, most of it `malloc`/`free`).
#[derive(Default)]
struct Slot {
    /// The time slot's index, `None` before the first sample of one.
    index: Option<usize>,
    /// Samples so far in the slot, less one.
    seq: u64,
    /// Values per row.
    width: usize,
    /// The sequence number of each kept row: `[first, last, min of column 0.., max of column 0..]`.
    seqs: Vec<u64>,
    /// Those rows, `width` values each.
    rows: Vec<f64>,
    /// The sample being kept, `(t, x, y)`.
    row: Vec<f64>,
    /// [`PlotBuffer::flush`]'s time order of the kept rows.
    order: Vec<usize>,
}

impl Slot {
    fn keep(&mut self, k: usize) {
        let w = self.width;
        self.rows[k * w..(k + 1) * w].copy_from_slice(&self.row);
        self.seqs[k] = self.seq;
    }
}

impl PlotBuffer {
    /// A buffer over `[t0, t1]` with `buckets` time slots (at most `2 + 2·columns` samples
    /// each).
    pub fn new(t0: f64, t1: f64, buckets: usize) -> Self {
        PlotBuffer {
            names: Vec::new(),
            columns: Vec::new(),
            t0,
            t1,
            buckets: buckets.max(1),
            slot: Slot::default(),
        }
    }
    /// Column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }
    fn index(&self, t: f64) -> usize {
        let span = self.t1 - self.t0;
        if span.is_nan() || span <= 0.0 || !t.is_finite() {
            return 0;
        }
        let f = ((t - self.t0) / span).clamp(0.0, 1.0);
        ((f * self.buckets as f64) as usize).min(self.buckets - 1)
    }
    /// Appends the slot's kept rows to the columns in time order, each once.
    fn flush(&mut self) {
        let s = &mut self.slot;
        if s.index.take().is_none() {
            return;
        }
        s.order.clear();
        s.order.extend(0..s.seqs.len());
        // stable: rows of one sample (the same values) stay together, and one is kept
        s.order.sort_by_key(|&k| s.seqs[k]);
        s.order.dedup_by_key(|k| s.seqs[*k]);
        let w = s.width;
        for &k in &s.order {
            for (c, &v) in self.columns.iter_mut().zip(&s.rows[k * w..(k + 1) * w]) {
                c.push(v);
            }
        }
    }
    /// Keep the last slot's samples (call once the run has ended).
    pub fn finish(&mut self) {
        self.flush();
    }
}

impl Recorder for PlotBuffer {
    fn begin(&mut self, s: &[String], o: &[String]) {
        self.names = crate::sim::column_names(s, o).into_iter().map(String::from).collect();
        self.columns = vec![Vec::new(); self.names.len()];
        self.slot.index = None;
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        let index = self.index(t);
        if self.slot.index.is_some_and(|i| i != index) {
            self.flush();
        }
        let s = &mut self.slot;
        s.row.clear();
        s.row.push(t);
        s.row.extend_from_slice(x);
        s.row.extend_from_slice(y);
        let n = s.row.len();
        if s.index.is_none() {
            // a new slot: the sample is first, last and every extreme
            s.index = Some(index);
            s.seq = 0;
            s.width = n;
            s.seqs.clear();
            s.seqs.resize(2 + 2 * n, 0);
            s.rows.clear();
            for _ in 0..2 + 2 * n {
                s.rows.extend_from_slice(&s.row);
            }
            return Flow::Continue;
        }
        s.seq += 1;
        for j in 0..n {
            // NaN never replaces a kept value (comparisons with NaN are false)
            let (lo, hi) = (2 + j, 2 + n + j);
            let kept_lo = s.rows[lo * n + j];
            if s.row[j] < kept_lo || kept_lo.is_nan() {
                s.keep(lo);
            }
            let kept_hi = s.rows[hi * n + j];
            if s.row[j] > kept_hi || kept_hi.is_nan() {
                s.keep(hi);
            }
        }
        s.keep(1);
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
    /// The terminal area the bar is drawn in, shared by runs in flight together.
    area: indicatif::MultiProgress,
    lines: Option<f64>,
    label: String,
    started: std::time::Instant,
    shown: bool,
    last_line: f64,
    t0: f64,
    span: f64,
}

impl Progress {
    /// Progress over `[t0, t_end]`, its bar (if any) in `area`: hidden until a run has taken a
    /// second, then on stderr.
    pub fn new(
        label: &str,
        t0: f64,
        t_end: f64,
        mode: ProgressMode,
        area: &indicatif::MultiProgress,
    ) -> Self {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let b = area.add(indicatif::ProgressBar::new(1000));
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
            area: area.clone(),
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
            // once for the area (another run in flight may have shown it already)
            if self.area.is_hidden() {
                self.area.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(buf: &mut PlotBuffer, n: usize, f: impl Fn(f64) -> f64) {
        buf.begin(&["x".to_string()], &[]);
        for k in 0..=n {
            let t = k as f64 / n as f64 * 10.0;
            buf.sample(t, &[f(t)], &[]);
        }
        buf.finish();
    }

    #[test]
    fn a_narrow_spike_in_a_long_run_survives_decimation() {
        // 10^6 samples, one of them a spike; every-n-th decimation would lose it
        let mut buf = PlotBuffer::new(0.0, 10.0, 400);
        feed(&mut buf, 1_000_000, |t| if (t - 3.3333).abs() < 5e-6 { -7.0 } else { t.sin() });
        let x = buf.column("x").unwrap();
        assert!(x.contains(&-7.0));
        // the sine's extremes to the resolution of the samples
        let max = x.iter().copied().fold(f64::MIN, f64::max);
        assert!((max - 1.0).abs() < 1e-9, "{max}");
        // bounded: at most first, last, min and max of each of the 2 columns per slot
        assert!(x.len() <= 400 * 6, "{}", x.len());
    }

    /// The rows a slot keeps, by the definition: of each slot's samples the first, the last,
    /// and per column the first sample at its minimum and at its maximum (a NaN is replaced by
    /// the next value, never kept over one), each sample once, in time order.
    fn kept_by_definition(t0: f64, t1: f64, buckets: usize, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let slot_of =
            |t: f64| ((((t - t0) / (t1 - t0)).clamp(0.0, 1.0) * buckets as f64) as usize).min(buckets - 1);
        let mut out = Vec::new();
        let mut k = 0;
        while k < rows.len() {
            let mut end = k;
            while end < rows.len() && slot_of(rows[end][0]) == slot_of(rows[k][0]) {
                end += 1;
            }
            let slot = &rows[k..end];
            let mut keep = vec![0, slot.len() - 1];
            for j in 0..slot[0].len() {
                let (mut lo, mut hi) = (0, 0);
                for (i, r) in slot.iter().enumerate() {
                    if r[j] < slot[lo][j] || slot[lo][j].is_nan() {
                        lo = i;
                    }
                    if r[j] > slot[hi][j] || slot[hi][j].is_nan() {
                        hi = i;
                    }
                }
                keep.extend([lo, hi]);
            }
            keep.sort();
            keep.dedup();
            out.extend(keep.into_iter().map(|i| slot[i].clone()));
            k = end;
        }
        out
    }

    #[test]
    fn kept_rows_are_those_of_the_definition_nans_and_ties_included() {
        // three columns with ties, NaNs (also at a slot's start) and runs of equal values
        let rows: Vec<Vec<f64>> = (0..5000)
            .map(|k| {
                let t = k as f64 * 2e-3;
                let a = if k % 97 == 0 { f64::NAN } else { ((k * 7919) % 101) as f64 };
                let b = if k % 50 == 0 { f64::NAN } else { (t * 3.0).sin().round() };
                vec![t, a, b]
            })
            .collect();
        for buckets in [1, 7, 400, 20_000] {
            let mut buf = PlotBuffer::new(0.0, 10.0, buckets);
            buf.begin(&["a".to_string()], &["b".to_string()]);
            for r in &rows {
                buf.sample(r[0], &r[1..2], &r[2..]);
            }
            buf.finish();
            let want = kept_by_definition(0.0, 10.0, buckets, &rows);
            let got: Vec<Vec<f64>> =
                (0..buf.columns[0].len()).map(|i| buf.columns.iter().map(|c| c[i]).collect()).collect();
            assert_eq!(got.len(), want.len(), "buckets {buckets}");
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    g.iter().zip(w).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "buckets {buckets}: {g:?} vs {w:?}"
                );
            }
        }
    }

    #[test]
    fn the_last_sample_is_kept_and_times_stay_ordered() {
        for n in [7, 1000, 12_345] {
            let mut buf = PlotBuffer::new(0.0, 10.0, 100);
            feed(&mut buf, n, |t| t * t);
            let t = buf.column("t").unwrap();
            assert_eq!(*t.last().unwrap(), 10.0, "n = {n}");
            assert_eq!(t[0], 0.0);
            assert!(t.windows(2).all(|w| w[1] > w[0]), "n = {n}");
            // fewer samples than slots: every one kept
            if n < 100 {
                assert_eq!(t.len(), n + 1);
            }
        }
    }

    #[test]
    fn the_coulomb_oscillators_plot_data_ends_at_t_end() {
        // the shipped figure's line stopped at 9.72 s of 10 s: the last row was dropped
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../experiments/coulomb_oscillator.toml"
        ))
        .unwrap();
        let exp = crate::experiment::Experiment::from_toml(&text).unwrap();
        let mut run = exp.runs().unwrap().remove(0);
        let mut buf = PlotBuffer::new(run.scenario.t0, run.scenario.t_end, 4000);
        run.execute(&mut buf);
        buf.finish();
        assert_eq!(*buf.column("t").unwrap().last().unwrap(), run.scenario.t_end);
    }
}
