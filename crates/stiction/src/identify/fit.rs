//! A fit file read and checked, with its data loaded: [`Fit`]. Running it is `Fit::run`
//! (`identify/mod.rs`), which sends each model to the driver or the recipe.

use super::data::Dataset;
use super::spec::{FitFile, Mode};
use crate::scenario::SpecError;
use std::path::{Path, PathBuf};

/// A fit, read and checked: the file, its folder and the loaded data.
#[derive(Debug, Clone)]
pub struct Fit {
    /// The parsed file.
    pub file: FitFile,
    /// The folder paths in the file are relative to.
    pub base: PathBuf,
    /// The measurement, loaded and checked.
    pub data: Dataset,
}

impl Fit {
    /// Read a fit file and its data.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SpecError> {
        let path = path.as_ref();
        let src = crate::scenario::read_text(path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml(&src, &base)
            .map_err(|e| SpecError { message: format!("{}: {}", path.display(), e.message), ..e })
    }

    /// A fit from the text of a fit file whose relative paths start at `base`.
    pub fn from_toml(src: &str, base: &Path) -> Result<Self, SpecError> {
        let file: FitFile = toml::from_str(src).map_err(|e| {
            let line = e.span().map(|s| crate::scenario::byte_to_line(src, s.start));
            let path = line.and_then(|l| crate::scenario::error::path_at_line(src, l)).unwrap_or_default();
            SpecError { path, line, message: crate::scenario::error::toml_message(src, &e) }
        })?;
        let locate = |e: SpecError| e.locate(Some(src));
        crate::scenario::error::check_stem("fit.name", &file.fit.name).map_err(locate)?;
        if file.model.is_empty() {
            return Err(SpecError::at(
                "model",
                "no [[model]] to fit: add one, e.g. [[model]] label = \"lugre\"",
            ));
        }
        for (k, m) in file.model.iter().enumerate() {
            crate::scenario::error::check_stem(&format!("model[{k}].label"), &m.label)?;
            if let Some(j) = file.model[..k].iter().position(|n| n.label == m.label) {
                return Err(SpecError::at(
                    format!("model[{k}].label"),
                    format!(
                        "`{}` is also the label of model[{j}]: their outputs would overwrite each other",
                        m.label
                    ),
                ));
            }
        }
        let f = &file.fit;
        if f.max_iter == 0 || f.max_iter > 100_000 {
            return Err(locate(SpecError::at(
                "fit.max_iter",
                format!("value {} is out of range: allowed [1, 100000]", f.max_iter),
            )));
        }
        if f.multistart > 1000 {
            return Err(locate(SpecError::at(
                "fit.multistart",
                format!("value {} is out of range: allowed [0, 1000]", f.multistart),
            )));
        }
        if !(f.max_step > 0.0 && f.max_step <= 10.0) {
            return Err(locate(SpecError::at(
                "fit.max_step",
                format!("value {} is out of range: allowed (0, 10]", f.max_step),
            )));
        }
        if !(f.rtol > 0.0 && f.rtol < 1e-2) {
            return Err(locate(SpecError::at(
                "fit.rtol",
                format!("value {} is out of range: allowed (0, 0.01)", f.rtol),
            )));
        }
        let data = file.data.load(base).map_err(locate)?;
        Ok(Fit { file, base: base.to_path_buf(), data })
    }

    /// The data role fitted (`f`, or `x` in simulation mode unless the file says).
    pub fn signal(&self) -> &str {
        match (&self.file.fit.signal, self.file.fit.mode) {
            (Some(s), _) => s,
            (None, Mode::Simulation) => "x",
            _ => "f",
        }
    }
}
