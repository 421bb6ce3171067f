//! CSV output: every sample of a run as a row, streamed to disk by a writer thread.

use super::cells::push_cell;
use crate::core::units::{is_code, label, UnitSystem};
use crate::sim::{Flow, Recorder};
use std::io::Write;

/// Rows a CSV chunk holds before it is handed to the writer thread.
const CSV_CHUNK_ROWS: usize = 1024;
/// Chunks in flight between a run and its CSV writer (the memory bound).
const CSV_CHUNKS_IN_FLIGHT: usize = 4;

/// Streams every sample as a CSV row (`t`, states, outputs) through the writer `W`.
///
/// The rows are formatted and written by a thread of their own, handed over in chunks of
/// [`CSV_CHUNK_ROWS`] rows through a bounded channel (at most [`CSV_CHUNKS_IN_FLIGHT`] chunks
/// in memory). Why: formatting the digits was 25–45 % of the CPU of a run that writes every
/// sample (perf, `reset_integral_coulomb --no-plots`); on its own thread it overlaps the
/// simulation. The bytes are those of a row-at-a-time writer (tested).
pub struct CsvRecorder<W: Write + Send + 'static> {
    /// The writer until [`Recorder::begin`] hands it to the thread.
    w: Option<W>,
    units: UnitSystem,
    width: usize,
    chunk: Vec<f64>,
    tx: Option<std::sync::mpsc::SyncSender<Vec<f64>>>,
    writer: Option<std::thread::JoinHandle<std::io::Result<W>>>,
    /// The header's I/O error, if any (the run is stopped on it).
    error: Option<std::io::Error>,
}

impl<W: Write + Send + 'static> CsvRecorder<W> {
    /// Write to `w`; the header names each column with its unit, `x [m]` (pandas reads it as
    /// the column name; our data readers match `x` to `x [m]`).
    pub fn new(w: W, units: UnitSystem) -> Self {
        CsvRecorder { w: Some(w), units, width: 0, chunk: Vec::new(), tx: None, writer: None, error: None }
    }
    /// Write the last rows, flush, and report the first I/O error (a failing write stops the
    /// run at the next chunk).
    pub fn finish(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let Some(tx) = self.tx.take() {
            if !self.chunk.is_empty() {
                // a closed channel means the writer failed: its error is returned below
                let _ = tx.send(std::mem::take(&mut self.chunk));
            }
        }
        let mut w = match self.writer.take() {
            Some(h) => h.join().map_err(|_| std::io::Error::other("the CSV writer thread panicked"))??,
            None => self.w.take().expect("a recorder not begun keeps its writer"),
        };
        w.flush()
    }
}

impl<W: Write + Send + 'static> Recorder for CsvRecorder<W> {
    fn begin(&mut self, s: &[String], o: &[String]) {
        let names = crate::sim::column_names(s, o);
        let code: Vec<bool> = names.iter().map(|n| is_code(n)).collect();
        let head: Vec<String> = names.iter().map(|n| label(n, self.units)).collect();
        let Some(mut w) = self.w.take() else { return };
        // names are identifiers with a unit, `x [m]`: nothing a CSV reader needs quoted
        if let Err(e) = writeln!(w, "{}", head.join(",")) {
            self.error = Some(e);
            self.w = Some(w);
            return;
        }
        let width = names.len().max(1);
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<f64>>(CSV_CHUNKS_IN_FLIGHT);
        self.writer = Some(std::thread::spawn(move || {
            // one reused text buffer per chunk; numbers need no CSV quoting
            let mut text = String::new();
            for chunk in rx {
                text.clear();
                for row in chunk.chunks_exact(width) {
                    for (k, &v) in row.iter().enumerate() {
                        if k > 0 {
                            text.push(',');
                        }
                        push_cell(&mut text, v, code[k]);
                    }
                    text.push('\n');
                }
                w.write_all(text.as_bytes())?;
            }
            Ok(w)
        }));
        self.tx = Some(tx);
        self.width = width;
        self.chunk = Vec::with_capacity(width * CSV_CHUNK_ROWS);
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        let Some(tx) = &self.tx else { return Flow::Stop };
        debug_assert_eq!(1 + x.len() + y.len(), self.width);
        self.chunk.push(t);
        self.chunk.extend_from_slice(x);
        self.chunk.extend_from_slice(y);
        if self.chunk.len() >= self.width * CSV_CHUNK_ROWS {
            let full = std::mem::replace(&mut self.chunk, Vec::with_capacity(self.width * CSV_CHUNK_ROWS));
            if tx.send(full).is_err() {
                // the writer stopped on an I/O error, which `finish` returns
                return Flow::Stop;
            }
        }
        Flow::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A writer into shared bytes that fails once it holds `limit` bytes.
    #[derive(Clone)]
    struct Shared(Arc<Mutex<Vec<u8>>>, usize);
    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            let mut v = self.0.lock().unwrap();
            if v.len() + b.len() > self.1 {
                return Err(std::io::Error::other("disk full"));
            }
            v.extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn row(k: usize) -> (f64, [f64; 2], [f64; 1]) {
        let t = k as f64 * 0.1;
        let x = if k % 977 == 5 { f64::NAN } else { (t * 1.3).sin() * 1e-7 };
        (t, [x, -1.0 / (1.0 + k as f64)], [(k % 3) as f64])
    }

    #[test]
    fn the_threaded_rows_are_the_bytes_of_a_row_at_a_time_writer() {
        let names = (vec!["x".to_string(), "v".to_string()], vec!["mode".to_string()]);
        // none, less than a chunk, chunks and a part, exactly two chunks
        for n in [0, 7, 2 * CSV_CHUNK_ROWS + 333, 2 * CSV_CHUNK_ROWS] {
            let out = Shared(Arc::new(Mutex::new(Vec::new())), usize::MAX);
            let mut rec = CsvRecorder::new(out.clone(), UnitSystem::Linear);
            rec.begin(&names.0, &names.1);
            let mut want = String::from("t [s],x [m],v [m/s],mode [-]\n");
            for k in 0..n {
                let (t, x, y) = row(k);
                assert_eq!(rec.sample(t, &x, &y), Flow::Continue);
                for (i, (v, int)) in
                    [(t, false), (x[0], false), (x[1], false), (y[0], true)].into_iter().enumerate()
                {
                    if i > 0 {
                        want.push(',');
                    }
                    push_cell(&mut want, v, int);
                }
                want.push('\n');
            }
            rec.finish().unwrap();
            assert_eq!(String::from_utf8(out.0.lock().unwrap().clone()).unwrap(), want, "{n} rows");
        }
    }

    #[test]
    fn a_failing_write_stops_the_run_and_finish_returns_it() {
        let out = Shared(Arc::new(Mutex::new(Vec::new())), 50_000);
        let mut rec = CsvRecorder::new(out, UnitSystem::Linear);
        rec.begin(&["x".to_string(), "v".to_string()], &["mode".to_string()]);
        let stopped = (0..100 * CSV_CHUNK_ROWS).find(|&k| {
            let (t, x, y) = row(k);
            rec.sample(t, &x, &y) == Flow::Stop
        });
        // stopped within the chunks in flight after the write that failed
        let k = stopped.expect("the run is stopped");
        assert!(k < 50_000 / 20 + (CSV_CHUNKS_IN_FLIGHT + 2) * CSV_CHUNK_ROWS, "stopped at row {k}");
        let e = rec.finish().unwrap_err();
        assert_eq!(e.to_string(), "disk full");
    }
}
