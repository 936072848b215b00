//! A heat map PNG: a table of values over two axes (a power matrix over Hs and Tp), each cell
//! coloured by its value on a viridis-like scale and labelled with it, a colour bar with the
//! range, the axes' values at the cell centres. Same size, font and encoder as the line plots
//! ([`super`]).

use super::{draw_text, encode_png, text_width, HEIGHT, WIDTH};

/// Margins (px): left, right (the colour bar), top, bottom.
const MARGIN: (i32, i32, i32, i32) = (110, 150, 76, 64);

/// Anchors of the colour scale from low to high (viridis at 0, ¼, ½, ¾, 1).
const SCALE: [(f64, f64, f64); 5] = [
    (68.0, 1.0, 84.0),
    (59.0, 82.0, 139.0),
    (33.0, 145.0, 140.0),
    (94.0, 201.0, 98.0),
    (253.0, 231.0, 37.0),
];

/// The colour of s ∈ [0, 1] (clamped), linear between the anchors.
fn colour(s: f64) -> (u8, u8, u8) {
    let s = s.clamp(0.0, 1.0) * (SCALE.len() - 1) as f64;
    let i = (s.floor() as usize).min(SCALE.len() - 2);
    let f = s - i as f64;
    let (a, b) = (SCALE[i], SCALE[i + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn fill(buf: &mut [u8], (x0, y0, x1, y1): (i32, i32, i32, i32), rgb: (u8, u8, u8)) {
    let (w, h) = (WIDTH as i32, HEIGHT as i32);
    for y in y0.max(0)..y1.min(h) {
        for x in x0.max(0)..x1.min(w) {
            let o = 3 * (y * w + x) as usize;
            buf[o..o + 3].copy_from_slice(&[rgb.0, rgb.1, rgb.2]);
        }
    }
}

fn centred(buf: &mut [u8], x: i32, y: i32, s: &str, rgb: (u8, u8, u8)) {
    draw_text(buf, x - text_width(s) / 2, y, s, rgb);
}

/// The labels of a heat map.
pub struct Labels<'a> {
    /// Title, on top.
    pub title: &'a str,
    /// A second line under the title (empty: none).
    pub subtitle: &'a str,
    /// Under the x axis.
    pub x: &'a str,
    /// Over the y axis' values.
    pub y: &'a str,
    /// Over the colour bar (the values' unit).
    pub unit: &'a str,
}

/// The PNG bytes of the heat map of `values[iy][ix]` over `xs` (columns) and `ys` (rows, the
/// first at the bottom); a non-finite value is a grey cell labelled `-`. Each cell is labelled
/// with `format(value)`. Err when the table's shape does not match the axes or it is empty.
pub fn heatmap_png(
    labels: &Labels,
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<f64>],
    format: impl Fn(f64) -> String,
) -> Result<Vec<u8>, String> {
    if xs.is_empty() || ys.is_empty() {
        return Err("heat map: no values".into());
    }
    if values.len() != ys.len() || values.iter().any(|r| r.len() != xs.len()) {
        return Err(format!(
            "heat map: expected {} rows of {} values",
            ys.len(),
            xs.len()
        ));
    }
    let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (ml, mr, mt, mb) = MARGIN;
    let (w, h) = (WIDTH as i32, HEIGHT as i32);
    let (px0, px1, py0, py1) = (ml, w - mr, mt, h - mb);
    let cw = (px1 - px0) as f64 / xs.len() as f64;
    let ch = (py1 - py0) as f64 / ys.len() as f64;
    let ink = (20, 20, 20);
    let mut buf = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    for (iy, row) in values.iter().enumerate() {
        // the first row at the bottom
        let y1 = py1 - (iy as f64 * ch).round() as i32;
        let y0 = py1 - ((iy + 1) as f64 * ch).round() as i32;
        for (ix, &v) in row.iter().enumerate() {
            let x0 = px0 + (ix as f64 * cw).round() as i32;
            let x1 = px0 + ((ix + 1) as f64 * cw).round() as i32;
            let (rgb, text) = if v.is_finite() {
                (colour((v - lo) / span), format(v))
            } else {
                ((190, 190, 190), "-".to_string())
            };
            fill(&mut buf, (x0 + 1, y0 + 1, x1 - 1, y1 - 1), rgb);
            // light cells get dark text
            let light = 0.299 * rgb.0 as f64 + 0.587 * rgb.1 as f64 + 0.114 * rgb.2 as f64 > 140.0;
            let tc = if light { ink } else { (255, 255, 255) };
            centred(&mut buf, (x0 + x1) / 2, (y0 + y1) / 2 - 7, &text, tc);
        }
        let ty = (y0 + y1) / 2 - 7;
        let s = format!("{}", ys[iy]);
        draw_text(&mut buf, px0 - 10 - text_width(&s), ty, &s, ink);
    }
    for (ix, x) in xs.iter().enumerate() {
        let cx = px0 + ((ix as f64 + 0.5) * cw).round() as i32;
        centred(&mut buf, cx, py1 + 8, &format!("{x}"), ink);
    }
    centred(&mut buf, w / 2, 8, labels.title, ink);
    centred(&mut buf, w / 2, 30, labels.subtitle, ink);
    centred(&mut buf, (px0 + px1) / 2, py1 + 36, labels.x, ink);
    draw_text(&mut buf, 8, py0 - 22, labels.y, ink);
    // the colour bar: low at the bottom
    let (bx0, bx1) = (px1 + 30, px1 + 60);
    for y in py0..py1 {
        let s = (py1 - y) as f64 / (py1 - py0) as f64;
        fill(&mut buf, (bx0, y, bx1, y + 1), colour(s));
    }
    centred(&mut buf, (bx0 + bx1) / 2, py0 - 22, labels.unit, ink);
    if lo.is_finite() {
        draw_text(&mut buf, bx1 + 6, py0, &format(hi), ink);
        draw_text(&mut buf, bx1 + 6, py1 - 14, &format(lo), ink);
    }
    let mut bytes = Vec::with_capacity(1 << 17);
    encode_png(&mut bytes, &buf).map_err(|e| format!("encoding the heat map: {e}"))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scale runs from viridis' dark violet to its yellow; a cell's colour is its value's.
    #[test]
    fn test_colour_scale_ends_and_cells() {
        assert_eq!(colour(0.0), (68, 1, 84));
        assert_eq!(colour(1.0), (253, 231, 37));
        assert_eq!(colour(0.5), (33, 145, 140));
        let png = heatmap_png(
            &Labels {
                title: "t",
                subtitle: "",
                x: "Tp (s)",
                y: "Hs (m)",
                unit: "kW",
            },
            &[6.0, 8.0],
            &[1.0, 2.0],
            &[vec![0.0, 1.0], vec![2.0, f64::NAN]],
            |v| format!("{v:.1}"),
        )
        .unwrap();
        let img = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = img.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        let px = |x: i32, y: i32| {
            let o = 3 * (y * WIDTH as i32 + x) as usize;
            (buf[o], buf[o + 1], buf[o + 2])
        };
        let (ml, mr, mt, mb) = MARGIN;
        let (px0, px1, py0, py1) = (ml, WIDTH as i32 - mr, mt, HEIGHT as i32 - mb);
        // bottom-left cell (row 0, value 0) near its corner: the low end; top-left (value 2):
        // the high end; top-right (NaN): grey
        assert_eq!(px(px0 + 4, py1 - 4), colour(0.0));
        assert_eq!(px(px0 + 4, py0 + 4), colour(1.0));
        assert_eq!(px(px1 - 4, py0 + 4), (190, 190, 190));
        assert_eq!(px(px1 - 4, py1 - 4), colour(0.5));
        assert!(heatmap_png(
            &Labels {
                title: "t",
                subtitle: "",
                x: "x",
                y: "y",
                unit: "u"
            },
            &[1.0],
            &[1.0, 2.0],
            &[vec![1.0]],
            |v| format!("{v}"),
        )
        .is_err());
    }
}
