//! PNG files of the figures: drawn into an RGB buffer by plotters, encoded here.
//!
//! plotters' own `BitMapBackend::new(path, …)` saves through the `image` crate, whose PNG
//! encoder chooses each row's filter adaptively: it filters every row five ways and keeps the
//! smallest, ~16 % of a whole `stiction run` with ten figures (`smc_continuous`, perf). One
//! filter for every row does a fifth of that work; of the five, Paeth keeps the files nearly as
//! small (the same fast deflate; `smc_continuous`'s ten figures: 618 kB against 573 kB
//! adaptive, where `Up` gave 1.28 MB, `Sub` 1.24 MB, none 9.4 MB) and the run's CPU time
//! 12 % lower (medians of five interleaved runs, 145 ms against 163 ms). The pixels are the
//! same: only the encoding differs (tested by decoding).

use std::io::BufWriter;
use std::path::Path;

use super::stroke::{paint, Stroke};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Draws a `w × h` figure with `draw`, paints the strokes it leaves (the curves, see
/// [`stroke`](super::stroke)) over it, and writes it to `path` as an 8-bit RGB PNG.
pub(crate) fn write<F>(path: &Path, (w, h): (u32, u32), draw: F) -> Result<(), String>
where
    F: FnOnce(DrawingArea<BitMapBackend<'_>, Shift>, &mut Vec<Stroke>) -> Result<(), String>,
{
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    let mut strokes = Vec::new();
    draw(BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area(), &mut strokes)?;
    paint(&mut buf, (w, h), &strokes);
    encode(path, (w, h), &buf)
}

/// Writes the RGB pixels `rgb` (`w × h`, row-major) to `path`.
fn encode(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<(), String> {
    let e = |err: &dyn std::fmt::Display| format!("{}: {err}", path.display());
    let file = std::fs::File::create(path).map_err(|err| e(&err))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::FilterType::Paeth);
    enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut writer = enc.write_header().map_err(|err| e(&err))?;
    writer.write_image_data(rgb).map_err(|err| e(&err))?;
    writer.finish().map_err(|err| e(&err))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The file decodes to exactly the pixels drawn (lines, text, fills).
    #[test]
    fn the_file_holds_the_drawn_pixels() {
        super::super::font::register_font();
        let dir = std::env::temp_dir().join(format!("stiction-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.png");
        let (w, h) = (320u32, 200u32);
        let draw = |root: DrawingArea<BitMapBackend<'_>, Shift>| -> Result<(), String> {
            let s = |x: &dyn std::fmt::Debug| format!("{x:?}");
            root.fill(&WHITE).map_err(|x| s(&x))?;
            let mut ch = ChartBuilder::on(&root)
                .caption("x(t)", ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(24)
                .y_label_area_size(30)
                .build_cartesian_2d(0.0..1.0, -1.0..1.0)
                .map_err(|x| s(&x))?;
            ch.configure_mesh().draw().map_err(|x| s(&x))?;
            let pts = (0..200).map(|k| (k as f64 / 199.0, (k as f64 * 0.1).sin()));
            ch.draw_series(LineSeries::new(pts, RED.stroke_width(2))).map_err(|x| s(&x))?;
            root.present().map_err(|x| s(&x))
        };
        write(&path, (w, h), |root, _| draw(root)).unwrap();
        let mut want = vec![0u8; (w * h * 3) as usize];
        draw(BitMapBackend::with_buffer(&mut want, (w, h)).into_drawing_area()).unwrap();

        let dec = png::Decoder::new(std::fs::File::open(&path).unwrap());
        let mut reader = dec.read_info().unwrap();
        let mut got = vec![0u8; reader.output_buffer_size()];
        let info = reader.next_frame(&mut got).unwrap();
        assert_eq!((info.width, info.height, info.color_type), (w, h, png::ColorType::Rgb));
        assert_eq!(&got[..info.buffer_size()], &want[..]);
        // something was drawn: not all background
        assert!(want.iter().any(|&b| b != 255));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_unwritable_path_is_an_error_naming_it() {
        let err = write(Path::new("/nonexistent-dir/x.png"), (10, 10), |_, _| Ok(())).unwrap_err();
        assert!(err.contains("/nonexistent-dir/x.png"), "{err}");
    }
}
