//! Anti-aliased polylines of a given width on a raster: the curves of the PNG figures.
//!
//! plotters draws a line wider than 1 px as a polygon and fills it with a scanline sweep that
//! allocates and sorts its edge list on every scanline, and blends every pixel through the
//! backend: drawing the curves was ~37 % of a whole `stiction run` with ten figures
//! (`smc_continuous`, perf). The figure's curves are instead collected while plotters draws
//! the rest ([`Stroke`]) and painted onto its pixels afterwards ([`paint`]; nothing is drawn
//! over the data area after the curves, so the layering is the same). Here a pixel's coverage is the exact area rule for a round-capped stroke
//! of half-width `w`, approximated by its distance `d` from the pixel's centre to the polyline,
//! `clamp(w + ½ − d, 0, 1)` (a one-pixel ramp at the edges: a horizontal 2-px line covers ½, 1,
//! ½ of three rows, sum 2), taken as the maximum over the polyline's segments, so that joints
//! and self-crossings are blended once, not twice. Only the pixels within reach of a segment
//! are visited: along its major axis, a band of at most `4w + 3` pixels. SVG output keeps
//! plotters' vector paths. A zig-zag of 1 000 segments 200 px tall (a chattering control
//! signal; 200 000 covered pixels): 17–37 ms as plotters' segments, ~9 ms here, where the
//! per-row bookkeeping of these short rows is what is left.

use plotters_backend::BackendCoord;
use std::cell::RefCell;

/// A polyline through pixel centres, stroked `2·half_width` px wide in `rgb` at opacity `alpha`.
pub(crate) struct Stroke {
    pub px: Vec<BackendCoord>,
    pub rgb: (u8, u8, u8),
    pub alpha: f64,
    pub half_width: f64,
}

/// Paints `strokes`, in order, onto the `w × h` RGB image `img` (row-major, 3 bytes a pixel):
/// each covered pixel becomes `old + (colour − old)·alpha·coverage`. Pixels outside the image
/// are left out.
pub(crate) fn paint(img: &mut [u8], (w, h): (u32, u32), strokes: &[Stroke]) {
    for s in strokes {
        let rgb = [s.rgb.0, s.rgb.1, s.rgb.2].map(f32::from);
        coverage(&s.px, s.half_width, |(x, y), c| {
            if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                let k = 3 * (y as usize * w as usize + x as usize);
                let a = (s.alpha * c) as f32;
                for (old, new) in img[k..k + 3].iter_mut().zip(rgb) {
                    let o = f32::from(*old);
                    *old = (o + (new - o) * a + 0.5) as u8;
                }
            }
        });
    }
}

/// The pieces of the polyline `px` inside the rectangle `[x0, x1] × [y0, y1]`: each segment
/// cut where it crosses the border (Liang–Barsky, the crossing rounded to the nearest pixel),
/// a new piece wherever the line re-enters. A curve beyond a panel's limits (`ylim`) is cut
/// at the frame, as plotters' paths are; clamping its vertices into the frame instead would
/// tilt every segment that crosses it and draw the excursion along the frame.
pub(crate) fn clip_polyline(
    px: &[BackendCoord],
    (x0, x1): (i32, i32),
    (y0, y1): (i32, i32),
) -> Vec<Vec<BackendCoord>> {
    let inside = |(x, y): BackendCoord| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    let mut pieces: Vec<Vec<BackendCoord>> = Vec::new();
    let mut open = false;
    if px.len() == 1 && inside(px[0]) {
        pieces.push(px.to_vec());
    }
    for seg in px.windows(2) {
        let (a, b) = (seg[0], seg[1]);
        let (ax, ay, dx, dy) = (a.0 as f64, a.1 as f64, (b.0 - a.0) as f64, (b.1 - a.1) as f64);
        // the parameter range [t0, t1] of a + t (b − a) inside the rectangle
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in
            [(-dx, ax - x0 as f64), (dx, x1 as f64 - ax), (-dy, ay - y0 as f64), (dy, y1 as f64 - ay)]
        {
            if p == 0.0 {
                if q < 0.0 {
                    t0 = 2.0; // parallel to this edge and outside it
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        if t0 > t1 {
            open = false;
            continue;
        }
        let at = |t: f64| ((ax + t * dx).round() as i32, (ay + t * dy).round() as i32);
        let (p0, p1) = (if t0 > 0.0 { at(t0) } else { a }, if t1 < 1.0 { at(t1) } else { b });
        if !open || t0 > 0.0 {
            pieces.push(vec![p0]);
        }
        pieces.last_mut().expect("a piece is open").push(p1);
        open = t1 >= 1.0;
    }
    pieces
}

thread_local! {
    /// Coverage over a polyline's bounding box, all zeros between calls (reset through the
    /// list of touched pixels, so that a call costs what it touches, not the box's area).
    static SCRATCH: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Calls `plot(pixel, coverage)` once for every pixel the polyline through the pixel centres
/// `px` covers, stroked `2·half_width` px wide with round caps and joins; coverage in (0, 1].
/// Fewer than two points draw nothing (as a polyline of no segment).
fn coverage(px: &[BackendCoord], half_width: f64, mut plot: impl FnMut(BackendCoord, f64)) {
    if px.len() < 2 {
        return;
    }
    let reach = half_width + 0.5;
    let pad = reach.ceil() as i64 + 1;
    let (mut x0, mut y0, mut x1, mut y1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
    for &(x, y) in px {
        (x0, y0, x1, y1) = (x0.min(x as i64), y0.min(y as i64), x1.max(x as i64), y1.max(y as i64));
    }
    let (x0, y0) = (x0 - pad, y0 - pad);
    let (w, h) = ((x1 + pad - x0 + 1) as usize, (y1 + pad - y0 + 1) as usize);
    // the buffer is taken out of its cell for the call: borrowed in place, its pointer was
    // reloaded from thread-local storage on every visited pixel
    let mut buf = SCRATCH.with(|cell| std::mem::take(&mut *cell.borrow_mut()));
    if buf.len() < w * h {
        buf.resize(w * h, 0.0);
    }
    {
        let buf = &mut buf[..w * h];
        // each covered pixel once, with its coordinates (no division by the width to find them)
        let mut touched: Vec<(u32, BackendCoord)> = Vec::new();
        for seg in px.windows(2) {
            let (a, b) = ((seg[0].0 as f64, seg[0].1 as f64), (seg[1].0 as f64, seg[1].1 as f64));
            band(a, b, reach, |x, y, dist| {
                let c = (reach - dist).min(1.0) as f32;
                if c > 0.0 {
                    let k = (x - x0) as usize + (y - y0) as usize * w;
                    let old = buf[k];
                    if old == 0.0 {
                        touched.push((k as u32, (x as i32, y as i32)));
                    }
                    buf[k] = old.max(c);
                }
            });
        }
        for &(k, p) in &touched {
            let k = k as usize;
            plot(p, f64::from(buf[k]));
            buf[k] = 0.0;
        }
    }
    SCRATCH.with(|cell| *cell.borrow_mut() = buf);
}

/// Visits the pixels `(x, y)` that may lie within `reach` of the segment `a`–`b`, with their
/// distance from it: along its major axis, each row or column of it widened by `reach` on both
/// sides.
#[inline(always)]
fn band(a: (f64, f64), b: (f64, f64), reach: f64, mut visit: impl FnMut(i64, i64, f64)) {
    if (b.1 - a.1).abs() > (b.0 - a.0).abs() {
        let t = |p: (f64, f64)| (p.1, p.0);
        band_along_x(t(a), t(b), reach, |m, n, d| visit(n, m, d));
    } else {
        band_along_x(a, b, reach, visit);
    }
}

/// [`band`] for a segment whose major axis is `x` (`|Δy| ≤ |Δx|`).
#[inline(always)]
fn band_along_x(a: (f64, f64), b: (f64, f64), reach: f64, mut visit: impl FnMut(i64, i64, f64)) {
    let (a, b) = if a.0 <= b.0 { (a, b) } else { (b, a) };
    let sg = Segment::new(a, b);
    let slope = if b.0 > a.0 { (b.1 - a.1) / (b.0 - a.0) } else { 0.0 };
    let y_at = |x: f64| a.1 + slope * (x.clamp(a.0, b.0) - a.0);
    // the pixel centres inside the real intervals that hold every point within `reach`
    for x in ceil(a.0 - reach)..=floor(b.0 + reach) {
        let (p, q) = (y_at(x as f64 - reach), y_at(x as f64 + reach));
        let (lo, hi) = (p.min(q) - reach, p.max(q) + reach);
        for y in ceil(lo)..=floor(hi) {
            visit(x, y, sg.distance((x as f64, y as f64)));
        }
    }
}

/// `⌊x⌋` for the pixel range of plot coordinates: without SSE4.1 `f64::floor` is a call into
/// libm, two per visited column.
#[inline(always)]
fn floor(x: f64) -> i64 {
    let t = x as i64;
    t - i64::from((t as f64) > x)
}

/// `⌈x⌉` (see [`floor`]).
#[inline(always)]
fn ceil(x: f64) -> i64 {
    let t = x as i64;
    t + i64::from((t as f64) < x)
}

/// A segment with what [`Segment::distance`] needs precomputed.
struct Segment {
    a: (f64, f64),
    d: (f64, f64),
    /// `1/|d|²`, 0 for a point.
    inv_len2: f64,
    /// `1/|d|`, 0 for a point.
    inv_len: f64,
}

impl Segment {
    fn new(a: (f64, f64), b: (f64, f64)) -> Segment {
        let d = (b.0 - a.0, b.1 - a.1);
        let len2 = d.0 * d.0 + d.1 * d.1;
        let (inv_len2, inv_len) = if len2 > 0.0 { (1.0 / len2, 1.0 / len2.sqrt()) } else { (0.0, 0.0) };
        Segment { a, d, inv_len2, inv_len }
    }
    /// Distance from `p` to the segment (to `a` where it is a point): beside the segment the
    /// distance from its line (no square root), beyond its ends the distance from the end.
    #[inline(always)]
    fn distance(&self, p: (f64, f64)) -> f64 {
        let (px, py) = (p.0 - self.a.0, p.1 - self.a.1);
        let s = (px * self.d.0 + py * self.d.1) * self.inv_len2;
        if s <= 0.0 {
            (px * px + py * py).sqrt()
        } else if s >= 1.0 {
            let (ex, ey) = (px - self.d.0, py - self.d.1);
            (ex * ex + ey * ey).sqrt()
        } else {
            (px * self.d.1 - py * self.d.0).abs() * self.inv_len
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn covered(px: &[BackendCoord], hw: f64) -> HashMap<BackendCoord, f64> {
        let mut m = HashMap::new();
        coverage(px, hw, |p, c| {
            assert!(m.insert(p, c).is_none(), "pixel {p:?} plotted twice");
            assert!(c > 0.0 && c <= 1.0);
        });
        m
    }

    /// Every pixel of the definition, by brute force over a box: the maximum over segments of
    /// `clamp(w + ½ − d, 0, 1)`.
    fn brute(px: &[BackendCoord], hw: f64) -> HashMap<BackendCoord, f64> {
        let mut m = HashMap::new();
        for x in -20..80 {
            for y in -20..80 {
                let c = px
                    .windows(2)
                    .map(|s| {
                        let f = |p: BackendCoord| (p.0 as f64, p.1 as f64);
                        (hw + 0.5 - Segment::new(f(s[0]), f(s[1])).distance((x as f64, y as f64))).min(1.0)
                            as f32
                    })
                    .fold(0.0f32, f32::max);
                if c > 0.0 {
                    m.insert((x, y), f64::from(c));
                }
            }
        }
        m
    }

    #[test]
    fn the_band_finds_every_pixel_of_the_definition() {
        let paths: [&[BackendCoord]; 6] = [
            &[(0, 0), (50, 0)],
            &[(0, 0), (0, 50)],
            &[(3, 7), (40, 19), (41, 60), (10, 55), (10, 55), (30, 2)],
            &[(5, 5), (6, 5), (6, 6), (7, 7), (7, 8), (9, 8)],
            &[(20, 20), (20, 20)],
            &[(0, 50), (50, 0), (0, 0), (50, 50)],
        ];
        for px in paths {
            for hw in [0.5, 1.0, 1.5] {
                assert_eq!(covered(px, hw), brute(px, hw), "{px:?} half-width {hw}");
            }
        }
    }

    #[test]
    fn the_distance_is_the_distance_to_the_nearest_point_of_the_segment() {
        let segs = [((0.0, 0.0), (10.0, 3.0)), ((5.0, 5.0), (5.0, 5.0)), ((2.0, 9.0), (-4.0, -1.0))];
        for (a, b) in segs {
            let sg = Segment::new(a, b);
            for x in -8..14 {
                for y in -6..12 {
                    let p = (x as f64 * 0.7, y as f64 * 0.9);
                    // the minimum over 10 001 points of the segment
                    let near = (0..=10_000)
                        .map(|k| {
                            let s = k as f64 / 10_000.0;
                            ((a.0 + s * (b.0 - a.0) - p.0).powi(2) + (a.1 + s * (b.1 - a.1) - p.1).powi(2))
                                .sqrt()
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        (sg.distance(p) - near).abs() < 2e-3,
                        "{a:?}-{b:?} at {p:?}: {} vs {near}",
                        sg.distance(p)
                    );
                    assert!(sg.distance(p) <= near + 1e-12);
                }
            }
        }
    }

    #[test]
    fn painting_blends_by_coverage_and_stays_inside_the_image() {
        let (w, h) = (20u32, 10u32);
        let mut img = vec![255u8; (w * h * 3) as usize];
        let line = Stroke { px: vec![(-5, 4), (30, 4)], rgb: (0, 0, 255), alpha: 1.0, half_width: 1.0 };
        paint(&mut img, (w, h), &[line]);
        let at = |x: usize, y: usize| &img[3 * (y * w as usize + x)..3 * (y * w as usize + x) + 3];
        assert_eq!(at(7, 4), &[0, 0, 255]);
        // coverage ½ on the rows beside it: halfway from white to blue
        assert_eq!(at(7, 3), &[128, 128, 255]);
        assert_eq!(at(7, 5), &[128, 128, 255]);
        assert_eq!(at(7, 2), &[255, 255, 255]);
        // half opacity halves the blend
        let mut img2 = vec![255u8; (w * h * 3) as usize];
        paint(
            &mut img2,
            (w, h),
            &[Stroke { px: vec![(0, 4), (19, 4)], rgb: (0, 0, 0), alpha: 0.5, half_width: 1.0 }],
        );
        assert_eq!(&img2[3 * (4 * 20 + 7)..3 * (4 * 20 + 7) + 3], &[128, 128, 128]);
    }

    #[test]
    fn floor_and_ceil_agree_with_the_library() {
        for x in [-3.5, -3.0, -2.999, -0.5, -0.0, 0.0, 0.25, 1.0, 7.999, 1e6 + 0.5, -1e6 - 0.5] {
            assert_eq!(floor(x), x.floor() as i64, "{x}");
            assert_eq!(ceil(x), x.ceil() as i64, "{x}");
        }
    }

    #[test]
    fn a_straight_line_is_as_wide_as_its_stroke_with_soft_edges() {
        let m = covered(&[(0, 10), (40, 10)], 1.0);
        // across the middle: rows 9, 10, 11 with coverage ½, 1, ½ (sum = width 2)
        let col: Vec<f64> = (5..=15).map(|y| m.get(&(20, y)).copied().unwrap_or(0.0)).collect();
        assert_eq!(col, vec![0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0]);
        // a 45° line: the same ink per unit length, within the distance rule's error
        let d = covered(&[(0, 0), (40, 40)], 1.0);
        let ink: f64 = d.iter().filter(|(p, _)| p.0 >= 10 && p.0 < 30).map(|(_, c)| c).sum();
        let want = 2.0 * 20.0 * 2f64.sqrt();
        assert!((ink / want - 1.0).abs() < 0.1, "{ink} vs {want}");
    }

    #[test]
    fn fewer_than_two_points_draw_nothing_and_scratch_is_left_clean() {
        assert!(covered(&[], 1.0).is_empty());
        assert!(covered(&[(3, 3)], 1.0).is_empty());
        // a second, smaller call sees no trace of a first one
        let _ = covered(&[(0, 0), (60, 60)], 1.0);
        assert_eq!(covered(&[(0, 0), (4, 0)], 1.0), brute(&[(0, 0), (4, 0)], 1.0));
        SCRATCH.with(|b| assert!(b.borrow().iter().all(|&c| c == 0.0)));
    }

    #[test]
    fn a_polyline_is_cut_at_the_frame_with_the_slopes_it_has() {
        let (xr, yr) = ((0, 100), (0, 50));
        // inside: itself
        let p = [(0, 0), (40, 20), (100, 50)];
        assert_eq!(clip_polyline(&p, xr, yr), vec![p.to_vec()]);
        // leaving through the top: cut where it crosses y = 50, not clamped to (100, 50)
        assert_eq!(clip_polyline(&[(0, 0), (100, 200)], xr, yr), vec![vec![(0, 0), (25, 50)]]);
        // out and back in: two pieces, each ending and starting on the frame
        let q = [(0, 10), (20, 90), (40, 10), (60, 10)];
        assert_eq!(
            clip_polyline(&q, xr, yr),
            vec![vec![(0, 10), (10, 50)], vec![(30, 50), (40, 10), (60, 10)]]
        );
        // wholly outside, or along an edge outside: nothing; a single point inside: itself
        assert!(clip_polyline(&[(0, 60), (100, 80)], xr, yr).is_empty());
        assert!(clip_polyline(&[(-5, 0), (-5, 50)], xr, yr).is_empty());
        assert_eq!(clip_polyline(&[(3, 3)], xr, yr), vec![vec![(3, 3)]]);
        // entering from below the frame and leaving through the top
        assert_eq!(clip_polyline(&[(0, -50), (100, 150)], xr, yr), vec![vec![(25, 0), (50, 50)]]);
    }
}
