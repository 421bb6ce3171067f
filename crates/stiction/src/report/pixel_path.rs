//! The vertices of a polyline that a raster can show.
//!
//! A plot draws a long run's kept samples (up to a few thousand per curve, see
//! [`PlotBuffer`](super::recorders::PlotBuffer)) as separate 2-px segments, and plotters
//! fills every segment as a polygon in pixel coordinates — about a fifth of a figure's time,
//! with an allocation per segment. Most of those segments are empty or redundant once the
//! points are rounded to pixels: on a 1000-px-wide panel consecutive samples of a slow
//! signal land on the same pixel, and a stuck phase is a run of pixels on one straight line.
//! [`visible_vertices`] keeps, in order, the first point, every point where the pixel path
//! turns (or reverses), and the last distinct pixel; it drops a point that repeats the
//! previous kept pixel and a point strictly inside a straight run (exactly collinear in
//! integer pixel coordinates, same direction). The polyline through the kept points passes
//! through the same pixel centres as the full one: the figure is the same up to how the
//! rasteriser rounds a long segment's edges against two short ones (tested on images).

/// Indices of the points of the pixel path `px` (the series' points rounded to the backend's
/// pixel coordinates, in drawing order) that a polyline needs, in order.
pub(crate) fn visible_vertices(px: &[(i32, i32)]) -> Vec<usize> {
    let Some(&first) = px.first() else { return Vec::new() };
    let mut kept = vec![0usize];
    // the end of the path so far (`pending`) and its pixel; `anchor`: the last kept pixel
    let (mut anchor, mut pending): ((i64, i64), Option<usize>) = (wide(first), None);
    for (i, &p) in px.iter().enumerate().skip(1) {
        let c = wide(p);
        let end = pending.map_or(anchor, |b| wide(px[b]));
        if c == end {
            continue;
        }
        if let Some(b) = pending {
            let b_px = wide(px[b]);
            let (d1, d2) = ((b_px.0 - anchor.0, b_px.1 - anchor.1), (c.0 - b_px.0, c.1 - b_px.1));
            let straight = d1.0 * d2.1 == d1.1 * d2.0 && d1.0 * d2.0 + d1.1 * d2.1 > 0;
            if !straight {
                kept.push(b);
                anchor = b_px;
            }
        }
        pending = Some(i);
    }
    kept.extend(pending);
    kept
}

fn wide(p: (i32, i32)) -> (i64, i64) {
    (p.0 as i64, p.1 as i64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    #[test]
    fn repeats_and_straight_runs_go_turns_and_reversals_stay() {
        assert!(visible_vertices(&[]).is_empty());
        assert_eq!(visible_vertices(&[(3, 4)]), vec![0]);
        assert_eq!(visible_vertices(&[(3, 4), (3, 4), (3, 4)]), vec![0]);
        // a horizontal run with repeats, then a turn upwards, then straight again
        let px = [(0, 0), (0, 0), (1, 0), (2, 0), (2, 0), (3, 0), (3, 1), (3, 2), (3, 3)];
        assert_eq!(visible_vertices(&px), vec![0, 5, 8]);
        // there and back along one line: the turning point stays
        assert_eq!(visible_vertices(&[(0, 0), (1, 0), (2, 0), (1, 0), (0, 0)]), vec![0, 2, 4]);
        // a diagonal of slope 1/2 is one segment, a kink in it is not
        assert_eq!(visible_vertices(&[(0, 0), (2, 1), (4, 2), (6, 3)]), vec![0, 3]);
        assert_eq!(visible_vertices(&[(0, 0), (2, 1), (4, 2), (6, 4)]), vec![0, 2, 3]);
        // far outside the panel (clipped lines): no overflow
        let far = [(i32::MIN, 0), (0, 0), (i32::MAX, 0), (i32::MAX, i32::MAX)];
        assert_eq!(visible_vertices(&far), vec![0, 2, 3]);
    }

    /// Draws `pts` as 2-px segments, every one or only the visible vertices, on a bitmap.
    fn render(pts: &[(f64, f64)], reduce: bool) -> Vec<u8> {
        let (w, h) = (400u32, 300u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let mut chart =
                ChartBuilder::on(&root).margin(8).build_cartesian_2d(0.0..10.0, -1.2..1.2).unwrap();
            let keep: Vec<usize> = if reduce {
                let px: Vec<(i32, i32)> = pts.iter().map(|p| chart.backend_coord(p)).collect();
                visible_vertices(&px)
            } else {
                (0..pts.len()).collect()
            };
            let kept: Vec<(f64, f64)> = keep.iter().map(|&i| pts[i]).collect();
            let style = RED.stroke_width(2);
            chart.draw_series(kept.windows(2).map(|s| PathElement::new(vec![s[0], s[1]], style))).unwrap();
        }
        buf
    }

    #[test]
    fn the_reduced_path_draws_the_same_figure() {
        // a slow sine with a stuck (constant) phase and a fast burst: 20 000 points on 384 px
        let pts: Vec<(f64, f64)> = (0..20_000)
            .map(|k| {
                let t = 10.0 * k as f64 / 19_999.0;
                let y = if (3.0..5.0).contains(&t) {
                    0.3
                } else {
                    (0.7 * t).sin() + 0.2 * (40.0 * t).sin() * (t > 7.0) as u8 as f64
                };
                (t, y)
            })
            .collect();
        let px_all = {
            let full = render(&pts, false);
            let reduced = render(&pts, true);
            let differ = full.chunks(3).zip(reduced.chunks(3)).filter(|(a, b)| a != b).count();
            let inked = full.chunks(3).filter(|p| p != &[255, 255, 255]).count();
            (differ, inked)
        };
        let (differ, inked) = px_all;
        assert!(inked > 1000, "the curve is drawn: {inked} px");
        // the same figure up to edge rounding: a few per cent of the inked pixels at most
        assert!(differ * 100 <= inked * 3, "{differ} of {inked} inked pixels differ");
    }
}
