//! `stiction reproduce`: run every shipped experiment, study, chart and fit and write an index
//! (`index.md`) of every figure with the file it came from, its source (paper, dissertation,
//! lecture) and the numbers it shows — the analysis results each test of ours checks.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The shipped kinds of file, their folder under the root, and how each is run.
const KINDS: [(&str, &str); 4] =
    [("experiments", "Experiments"), ("studies", "Studies"), ("charts", "Charts"), ("fits", "Fits")];

/// At most this many numbers listed per run.
const NUMBERS: usize = 8;

/// What one shipped file gave: a heading, a description, the figures, a table of numbers.
struct Entry {
    name: String,
    source_file: PathBuf,
    about: String,
    rows: Vec<(String, String, String)>,
    figures: Vec<PathBuf>,
    /// Figures of the variants one by one: linked, not shown (the compare figures show them).
    more: Vec<PathBuf>,
}

fn str_of(t: &toml::Table, section: &str, key: &str) -> String {
    t.get(section).and_then(|s| s.get(key)).and_then(|v| v.as_str()).unwrap_or("").to_string()
}

/// The numbers of a run's analyses, `key = value` joined.
fn numbers(analysis: &serde_json::Value) -> String {
    let mut v = Vec::new();
    crate::report::scalars("", analysis, &mut v);
    let shown: Vec<String> = v.iter().take(NUMBERS).map(|(k, x)| format!("{k} = {}", number(*x))).collect();
    let more =
        if v.len() > NUMBERS { format!(" (+{} more in the JSON)", v.len() - NUMBERS) } else { String::new() };
    if shown.is_empty() {
        return "no analysis: the figures are the result".to_string();
    }
    format!("{}{more}", shown.join(", "))
}

/// "description. Source: source." with the punctuation it lacks, `-` for a missing source.
fn about(description: &str, source: &str) -> String {
    let d = description.trim();
    let stop = if d.is_empty() || d.ends_with('.') { "" } else { "." };
    let source = if source.trim().is_empty() { "-" } else { source.trim().trim_end_matches('.') };
    format!("{d}{stop} Source: {source}.")
}

/// A number for the index: integers as integers, else six significant digits.
fn number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:.5e}")
    } else {
        let decimals = (5 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{x:.decimals$}")
    }
}

fn figures(files: impl IntoIterator<Item = PathBuf>) -> Vec<PathBuf> {
    files
        .into_iter()
        .filter(|f| matches!(f.extension().and_then(|e| e.to_str()), Some("png" | "svg")))
        .collect()
}

fn experiment(file: &Path, out: &Path) -> Result<Entry, String> {
    let e = crate::experiment::Experiment::from_file(file).map_err(|e| e.to_string())?;
    let mut runs = e.runs().map_err(|e| format!("{}: {e}", file.display()))?;
    let opts = crate::report::RunOptions {
        out_dir: out.to_path_buf(),
        formats: None,
        plots: None,
        progress: crate::report::recorders::ProgressMode::Off,
    };
    let results = crate::report::execute(&mut runs, &opts).map_err(|e| e.to_string())?;
    let sc = &runs[0].scenario;
    let mut rows = Vec::new();
    let mut more = Vec::new();
    for r in &results {
        let analysis = serde_json::to_value(&r.analysis).unwrap_or_default();
        rows.push((r.run.clone(), r.status.name().to_string(), numbers(&analysis)));
        more.extend(figures(r.files.iter().map(PathBuf::from)));
    }
    // the first run's figures (and the compare and summary figures of the set) are shown
    let first = figures(results[0].files.iter().map(PathBuf::from));
    more.retain(|f| !first.contains(f));
    let about = about(&sc.description, &sc.source);
    Ok(Entry { name: sc.name.clone(), source_file: file.to_path_buf(), about, rows, figures: first, more })
}

/// A study or chart: its JSON summary's numbers.
fn sweep(file: &Path, out: &Path) -> Result<Entry, String> {
    let text = crate::scenario::read_text(file).map_err(|e| e.to_string())?;
    let doc: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let (files, section) = if doc.contains_key("study") {
        let st = crate::experiment::study::Study::load(file).map_err(|e| e.to_string())?;
        (crate::report::study::sweep(&st, out, None, false).map_err(|e| e.to_string())?, "study")
    } else {
        let chart = crate::scenario::load_chart(file).map_err(|e| e.to_string())?;
        (crate::report::chart::sweep(&chart, out, None, false).map_err(|e| e.to_string())?, "chart")
    };
    let name = str_of(&doc, section, "name");
    let json = files.iter().find(|f| f.extension().is_some_and(|e| e == "json"));
    let summary: serde_json::Value = json
        .and_then(|j| std::fs::read_to_string(j).ok())
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let mut counts = summary.clone();
    if let Some(m) = counts.as_object_mut() {
        m.retain(|k, _| ["points", "classes", "status_counts", "statuses", "failed"].contains(&k.as_str()));
    }
    let about = about(&str_of(&doc, section, "description"), &str_of(&doc, section, "source"));
    let rows = vec![(name.clone(), "done".to_string(), numbers(&counts))];
    Ok(Entry {
        name,
        source_file: file.to_path_buf(),
        about,
        rows,
        figures: figures(files),
        more: Vec::new(),
    })
}

fn fit(file: &Path, out: &Path) -> Result<Entry, String> {
    let f = crate::identify::Fit::from_file(file).map_err(|e| e.to_string())?;
    let rep = crate::report::fit::run_with_progress(&f, false).map_err(|e| e.to_string())?;
    let files = crate::report::fit::write(&rep, out, true).map_err(|e| e.to_string())?;
    let table = crate::report::fit::table(&rep);
    let rows =
        vec![(rep.name.clone(), "done".to_string(), format!("see the table below\n\n```\n{table}```"))];
    Ok(Entry {
        name: rep.name.clone(),
        source_file: file.to_path_buf(),
        about: String::new(),
        rows,
        figures: figures(files),
        more: Vec::new(),
    })
}

/// What a reproduction gave.
pub struct Outcome {
    /// `index.md`.
    pub index: PathBuf,
    /// Files that could not be run, with why.
    pub failed: Vec<String>,
    /// Runs that ended in a numerical failure status (shown in the index too).
    pub statuses: Vec<String>,
}

/// A path relative to `base` for a link in the index (as given when it is not under `base`).
fn rel(p: &Path, base: &Path) -> String {
    p.strip_prefix(base).unwrap_or(p).display().to_string()
}

/// Run every shipped file under `root` (`experiments/`, `studies/`, `charts/`, `fits/`) whose
/// stem is in `only` (all when empty), writing into `out/<kind>/<name>/` and `out/index.md`.
/// Returns the index, the files that could not be run (with why) and the runs that ended in a
/// numerical failure status; progress on stderr unless `quiet`.
pub fn run(root: &Path, out: &Path, only: &[String], quiet: bool) -> Result<Outcome, String> {
    let mut index = format!(
        "# Figures of stiction {}\n\nWritten by `stiction reproduce` from the shipped files under `{}`. \
         Each section names the file, what it shows and its source, the numbers of its analyses \
         (the JSON beside each figure has them all), and its figures.\n",
        env!("CARGO_PKG_VERSION"),
        root.display()
    );
    let (mut failed, mut statuses) = (Vec::new(), Vec::new());
    let mut found = 0;
    for (dir, title) in KINDS {
        let mut files: Vec<PathBuf> = match std::fs::read_dir(root.join(dir)) {
            Ok(rd) => rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .collect(),
            Err(_) => continue,
        };
        files.sort();
        files.retain(|f| {
            only.is_empty() || f.file_stem().is_some_and(|s| only.iter().any(|o| s == o.as_str()))
        });
        if files.is_empty() {
            continue;
        }
        let _ = write!(index, "\n## {title}\n");
        for file in files {
            found += 1;
            let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("x").to_string();
            let dest = out.join(dir).join(&stem);
            std::fs::create_dir_all(&dest).map_err(|e| format!("{}: {e}", dest.display()))?;
            if !quiet {
                eprintln!("reproduce: {}", file.display());
            }
            let entry = match dir {
                "experiments" => experiment(&file, &dest),
                "fits" => fit(&file, &dest),
                _ => sweep(&file, &dest),
            };
            let e = match entry {
                Ok(e) => e,
                Err(why) => {
                    let _ = write!(index, "\n### {stem}\n\n**failed**: {why}\n");
                    failed.push(format!("{}: {why}", file.display()));
                    continue;
                }
            };
            let _ = write!(
                index,
                "\n### {} — `{}`\n\n{}\n\n| run | status | numbers |\n|---|---|---|\n",
                e.name,
                e.source_file.display(),
                e.about
            );
            for (run, status, nums) in &e.rows {
                let (first, rest) = nums.split_once('\n').unwrap_or((nums, ""));
                let _ = writeln!(index, "| {run} | {status} | {first} |");
                if !rest.is_empty() {
                    let _ = writeln!(index, "{rest}");
                }
                if status != "success" && status != "done" {
                    statuses.push(format!("{run}: ended with {status}"));
                }
            }
            index.push('\n');
            for f in &e.figures {
                let _ = writeln!(index, "![{}]({})\n", rel(f, out), rel(f, out));
            }
            if !e.more.is_empty() {
                let links: Vec<String> =
                    e.more.iter().map(|f| format!("[{}]({})", rel(f, out), rel(f, out))).collect();
                let _ = writeln!(index, "Each variant alone: {}\n", links.join(", "));
            }
        }
    }
    if found == 0 {
        return Err(format!(
            "no shipped files under {} (expected experiments/, studies/, charts/ or fits/{})",
            root.display(),
            if only.is_empty() { String::new() } else { format!(" with stems {}", only.join(", ")) }
        ));
    }
    let path = out.join("index.md");
    std::fs::write(&path, index).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Outcome { index: path, failed, statuses })
}
