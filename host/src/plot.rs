//! Self-contained PNG line plots: axes, ticks with numeric labels, a title, an x label and a
//! legend, drawn without system fonts.
//!
//! Lines are rasterized by `plotters` (bitmap backend, no font-kit/ttf); text is drawn with the
//! built-in 5×7 bitmap font below (with descenders) (printable ASCII; other characters show as
//! `?`, except `·` → `.`, `×` → `x`, `−` → `-`); the image is encoded with the `png` crate.

use plotters::prelude::*;
use std::path::Path;

pub mod heatmap;

/// Image width (px).
pub const WIDTH: u32 = 1000;
/// Image height (px).
pub const HEIGHT: u32 = 500;
/// Font pixel size multiplier (each glyph pixel is SCALE×SCALE image pixels).
const SCALE: i32 = 2;
/// Plot frame margins (px): left, right, top, bottom.
const MARGIN: (i32, i32, i32, i32) = (100, 24, 40, 60);

/// Line colours (the "tab10" palette), used in order and then repeated.
pub const COLOURS: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Writes a WIDTH×HEIGHT PNG at `path`: one line per `(name, values)` in `series` against `t`,
/// with the title on top, `x_label` under the x axis and a legend of the names. Non-finite values
/// break a line. Every series must have `t.len()` values; `t` must not be empty.
pub fn plot_png(
    path: &Path,
    title: &str,
    x_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<(), String> {
    let rgb = render(title, x_label, t, series)?;
    let file = std::fs::File::create(path)
        .map_err(|e| format!("{}: cannot create the plot: {e}", path.display()))?;
    encode_png(std::io::BufWriter::new(file), &rgb)
        .map_err(|e| format!("{}: writing the plot: {e}", path.display()))
}

/// Encodes a WIDTH×HEIGHT RGB8 buffer as PNG into `w`.
pub fn encode_png<W: std::io::Write>(w: W, rgb: &[u8]) -> Result<(), png::EncodingError> {
    encode_png_rows(w, rgb, HEIGHT)
}

/// Radius (px) of a marker ([`Panel::points`]).
const MARKER: i32 = 4;

/// One plot of [`stacked_png_bytes`]: as [`render`]'s arguments, and which series are drawn as
/// markers at their finite values instead of lines (`points[k]` for series k; missing = line).
pub struct Panel<'a> {
    /// Title, on top.
    pub title: &'a str,
    /// Under the x axis.
    pub x_label: &'a str,
    /// The x values.
    pub t: &'a [f64],
    /// The named series, `t.len()` values each.
    pub series: &'a [(String, Vec<f64>)],
    /// Markers instead of lines, per series.
    pub points: &'a [bool],
}

/// The PNG bytes of plots stacked top to bottom into one image of WIDTH × (panels · HEIGHT) —
/// e.g. an RAO's amplitude over its phase.
pub fn stacked_png_bytes(panels: &[Panel]) -> Result<Vec<u8>, String> {
    let mut rgb = Vec::with_capacity(panels.len() * (WIDTH * HEIGHT * 3) as usize);
    for p in panels {
        rgb.extend(render_axes(
            p.title, p.x_label, p.t, p.series, false, p.points,
        )?);
    }
    let mut bytes = Vec::with_capacity(1 << 18);
    encode_png_rows(&mut bytes, &rgb, HEIGHT * panels.len() as u32)
        .map_err(|e| format!("encoding the plot: {e}"))?;
    Ok(bytes)
}

/// Encodes a WIDTH×`height` RGB8 buffer as PNG into `w`.
fn encode_png_rows<W: std::io::Write>(
    w: W,
    rgb: &[u8],
    height: u32,
) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, WIDTH, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // fdeflate with the Up filter: 6× fewer instructions than the default (adaptive filter, zlib
    // level) for a 66 kB instead of a 7 kB file — the plot is written after the last step
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::Filter::Up);
    let mut w = enc.write_header()?;
    w.write_image_data(rgb)?;
    w.finish()
}

/// The PNG file's bytes of the plot [`plot_png`] would write.
pub fn png_bytes(
    title: &str,
    x_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<Vec<u8>, String> {
    let rgb = render(title, x_label, t, series)?;
    let mut bytes = Vec::with_capacity(1 << 17);
    encode_png(&mut bytes, &rgb).map_err(|e| format!("encoding the plot: {e}"))?;
    Ok(bytes)
}

/// The PNG bytes of a plot with a logarithmic y axis (ticks at decades, labelled `1e-3`): the
/// values are drawn as log10 v; non-positive values and those more than [`LOG_DECADES`] decades
/// under the largest are drawn at that floor.
pub fn png_bytes_log_y(
    title: &str,
    x_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<Vec<u8>, String> {
    let top = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .filter(|v| v.is_finite() && **v > 0.0)
        .fold(f64::NEG_INFINITY, |m, v| m.max(v.log10()));
    let floor = if top.is_finite() {
        top - LOG_DECADES
    } else {
        0.0
    };
    let logs: Vec<(String, Vec<f64>)> = series
        .iter()
        .map(|(n, v)| {
            (
                n.clone(),
                v.iter()
                    .map(|&x| {
                        if x.is_finite() && x > 0.0 {
                            x.log10().max(floor)
                        } else if x.is_nan() {
                            f64::NAN
                        } else {
                            floor
                        }
                    })
                    .collect(),
            )
        })
        .collect();
    let rgb = render_axes(title, x_label, t, &logs, true, &[])?;
    let mut bytes = Vec::with_capacity(1 << 17);
    encode_png(&mut bytes, &rgb).map_err(|e| format!("encoding the plot: {e}"))?;
    Ok(bytes)
}

/// Decades shown under the largest value by [`png_bytes_log_y`].
pub const LOG_DECADES: f64 = 7.0;

/// The plot as a WIDTH×HEIGHT RGB8 buffer (row-major, 3 bytes per pixel).
pub fn render(
    title: &str,
    x_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<Vec<u8>, String> {
    render_axes(title, x_label, t, series, false, &[])
}

/// A text label to draw after the plot: anchor (x, y) in pixels, text, alignment about x.
type Label = (i32, i32, String, Align);

/// The drawing area over the plot buffer.
type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// The plot frame in pixels (x px0..px1, y py0 (top)..py1 (bottom)) and the data ranges it
/// spans ([x0, x1], [y0, y1]).
struct Frame {
    px0: i32,
    px1: i32,
    py0: i32,
    py1: i32,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Frame {
    /// The pixel column of data x.
    fn sx(&self, x: f64) -> f64 {
        let (px0, px1, x0, x1) = (self.px0, self.px1, self.x0, self.x1);
        px0 as f64 + (x - x0) / (x1 - x0) * (px1 - px0) as f64
    }

    /// The pixel row of data y.
    fn sy(&self, y: f64) -> f64 {
        let (py0, py1, y0, y1) = (self.py0, self.py1, self.y0, self.y1);
        py1 as f64 - (y - y0) / (y1 - y0) * (py1 - py0) as f64
    }
}

/// The y ticks: a nice step in [y0, y1], or with `y_log` (the values are log10) whole decades.
fn y_ticks(y0: f64, y1: f64, y_log: bool) -> Ticks {
    if y_log {
        let t = nice_ticks(y0, y1, 8);
        if t.step >= 1.0 {
            t
        } else {
            Ticks {
                step: 1.0,
                values: (y0.ceil() as i64..=y1.floor() as i64)
                    .map(|k| k as f64)
                    .collect(),
            }
        }
    } else {
        nice_ticks(y0, y1, 8)
    }
}

/// [`render`], with `y_log`: the values are log10 of the quantity, ticked at whole decades.
fn render_axes(
    title: &str,
    x_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
    y_log: bool,
    points: &[bool],
) -> Result<Vec<u8>, String> {
    if t.is_empty() {
        return Err("plot: no data (empty time column)".into());
    }
    for (name, v) in series {
        if v.len() != t.len() {
            return Err(format!(
                "plot: series `{name}` has {} values for {} times",
                v.len(),
                t.len()
            ));
        }
    }
    let (x0, x1) = padded_range(t.iter().copied(), 0.0);
    let (y0, y1) = padded_range(series.iter().flat_map(|(_, v)| v.iter().copied()), 0.05);
    let (ml, mr, mt, mb) = MARGIN;
    let (w, h) = (WIDTH as i32, HEIGHT as i32);
    // frame: x px0..px1, y py0 (top)..py1 (bottom)
    let (px0, px1, py0, py1) = (ml, w - mr, mt, h - mb);
    let frame = Frame {
        px0,
        px1,
        py0,
        py1,
        x0,
        x1,
        y0,
        y1,
    };
    let xt = nice_ticks(x0, x1, 10);
    let yt = y_ticks(y0, y1, y_log);

    let mut buf = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    let mut labels: Vec<Label> = Vec::new();
    {
        let root = BitMapBackend::with_buffer(&mut buf, (WIDTH, HEIGHT)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
        let ink = RGBColor(40, 40, 40);
        draw_grid(&root, &frame, &xt, &yt, y_log, &mut labels)?;
        draw_series(&root, &frame, t, series, points)?;
        root.draw(&Rectangle::new([(px0, py0), (px1, py1)], ink))
            .map_err(e)?;
        // Legend, top right inside the frame.
        if !series.is_empty() {
            draw_legend(&root, &frame, series, points, &mut labels)?;
        }
        root.present().map_err(e)?;
    }
    labels.push((w / 2, 12, title.to_string(), Align::Centre));
    labels.push((
        (px0 + px1) / 2,
        py1 + 34,
        x_label.to_string(),
        Align::Centre,
    ));
    for (x, y, s, a) in &labels {
        let x = match a {
            Align::Left => *x,
            Align::Centre => x - text_width(s) / 2,
            Align::Right => x - text_width(s),
        };
        draw_text(&mut buf, x, *y, s, (20, 20, 20));
    }
    Ok(buf)
}

/// The grid lines and ticks at `xt` and `yt`, their labels added to `labels` (y as powers of
/// ten with `y_log`).
fn draw_grid(
    root: &Area<'_>,
    frame: &Frame,
    xt: &Ticks,
    yt: &Ticks,
    y_log: bool,
    labels: &mut Vec<Label>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
    let (px0, px1, py0, py1) = (frame.px0, frame.px1, frame.py0, frame.py1);
    let grid = RGBColor(225, 225, 225);
    let ink = RGBColor(40, 40, 40);
    for &x in &xt.values {
        let p = frame.sx(x).round() as i32;
        root.draw(&PathElement::new(vec![(p, py0), (p, py1)], grid))
            .map_err(e)?;
        root.draw(&PathElement::new(vec![(p, py1), (p, py1 + 6)], ink))
            .map_err(e)?;
        labels.push((p, py1 + 10, format_tick(x, xt.step), Align::Centre));
    }
    for &y in &yt.values {
        let p = frame.sy(y).round() as i32;
        root.draw(&PathElement::new(vec![(px0, p), (px1, p)], grid))
            .map_err(e)?;
        root.draw(&PathElement::new(vec![(px0 - 6, p), (px0, p)], ink))
            .map_err(e)?;
        let label = if y_log {
            format!("1e{}", y.round() as i64)
        } else {
            format_tick(y, yt.step)
        };
        labels.push((px0 - 10, p - 7, label, Align::Right));
    }
    Ok(())
}

/// Each series as polylines in its colour, broken at non-finite values (a lone point as a dot);
/// the series k with `points[k]` as markers (filled circles, radius [`MARKER`]) at its finite
/// values.
fn draw_series(
    root: &Area<'_>,
    frame: &Frame,
    t: &[f64],
    series: &[(String, Vec<f64>)],
    points: &[bool],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
    for (k, (_, v)) in series.iter().enumerate() {
        let (r, g, b) = COLOURS[k % COLOURS.len()];
        let style = ShapeStyle::from(RGBColor(r, g, b)).stroke_width(2);
        if points.get(k) == Some(&true) {
            for (ti, vi) in t.iter().zip(v) {
                if ti.is_finite() && vi.is_finite() {
                    let p = (frame.sx(*ti).round() as i32, frame.sy(*vi).round() as i32);
                    root.draw(&Circle::new(p, MARKER, style.filled()))
                        .map_err(e)?;
                }
            }
            continue;
        }
        let mut seg: Vec<(i32, i32)> = Vec::new();
        for (ti, vi) in t.iter().zip(v) {
            if ti.is_finite() && vi.is_finite() {
                let p = (frame.sx(*ti).round() as i32, frame.sy(*vi).round() as i32);
                if seg.last() != Some(&p) {
                    seg.push(p);
                }
            } else if !seg.is_empty() {
                root.draw(&PathElement::new(std::mem::take(&mut seg), style))
                    .map_err(e)?;
            }
        }
        if seg.len() == 1 {
            root.draw(&Circle::new(seg[0], 2, style.filled()))
                .map_err(e)?;
        } else if !seg.is_empty() {
            root.draw(&PathElement::new(seg, style)).map_err(e)?;
        }
    }
    Ok(())
}

/// The legend box, top right inside the frame: a line of each series' colour, its name added to
/// `labels`.
fn draw_legend(
    root: &Area<'_>,
    frame: &Frame,
    series: &[(String, Vec<f64>)],
    points: &[bool],
    labels: &mut Vec<Label>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
    let (px1, py0) = (frame.px1, frame.py0);
    let row = 9 * SCALE + 4;
    let name_w = series.iter().map(|(n, _)| text_width(n)).max().unwrap_or(0);
    let (lw, lh) = (name_w + 44, row * series.len() as i32 + 8);
    let (lx, ly) = (px1 - lw - 8, py0 + 8);
    root.draw(&Rectangle::new(
        [(lx, ly), (lx + lw, ly + lh)],
        WHITE.filled(),
    ))
    .map_err(e)?;
    root.draw(&Rectangle::new(
        [(lx, ly), (lx + lw, ly + lh)],
        RGBColor(160, 160, 160),
    ))
    .map_err(e)?;
    for (k, (name, _)) in series.iter().enumerate() {
        let (r, g, b) = COLOURS[k % COLOURS.len()];
        let yk = ly + 4 + row * k as i32 + row / 2;
        let style = ShapeStyle::from(RGBColor(r, g, b)).stroke_width(3);
        if points.get(k) == Some(&true) {
            root.draw(&Circle::new((lx + 20, yk), MARKER, style.filled()))
                .map_err(e)?;
        } else {
            root.draw(&PathElement::new(vec![(lx + 8, yk), (lx + 32, yk)], style))
                .map_err(e)?;
        }
        labels.push((lx + 38, yk - 7, name.clone(), Align::Left));
    }
    Ok(())
}

#[derive(Clone, Copy)]
enum Align {
    Left,
    Centre,
    Right,
}

/// [min, max] of the finite values, widened by `pad` × span on each side; a flat or empty range
/// is widened to a visible one.
fn padded_range(vals: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) || span == 0.0 {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

/// Tick positions inside [lo, hi] on a 1-2-5 × 10^k step.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// The tick spacing (1, 2 or 5 × 10^k, in the axis' units), > 0.
    pub step: f64,
    /// The tick positions, increasing multiples of `step` inside [lo, hi].
    pub values: Vec<f64>,
}

/// At most about `target` ticks on a "nice" step (1, 2 or 5 × 10^k) inside [lo, hi].
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let values = (first..=last).map(|k| k as f64 * step).collect();
    Ticks { step, values }
}

/// A tick label with as many digits as the step needs: fixed notation for steps between 1e-4 and
/// 1e5 (and values below 1e6), else scientific ("2.5e6").
pub fn format_tick(v: f64, step: f64) -> String {
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    let e_step = step.log10().floor() as i32;
    let big = v.abs().max(step);
    if (-4..=5).contains(&e_step) && big < 1e6 {
        let decimals = (-e_step).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        if v == 0.0 {
            return "0".into();
        }
        let e_v = v.abs().log10().floor() as i32;
        let digits = (e_v - e_step).max(0) as usize;
        format!("{v:.digits$e}")
    }
}

// ---------------------------------------------------------------------------------------------
// Bitmap font.
// ---------------------------------------------------------------------------------------------

/// Width (px) of `s` drawn at SCALE: 6 font pixels per character minus the last gap.
pub fn text_width(s: &str) -> i32 {
    let n = s.chars().count() as i32;
    if n == 0 {
        0
    } else {
        (6 * n - 1) * SCALE
    }
}

fn glyph(c: char) -> &'static [u8; 9] {
    let c = match c {
        '·' => '.',
        '×' => 'x',
        '−' | '–' => '-',
        c => c,
    };
    let i = c as u32;
    if (0x20..=0x7E).contains(&i) {
        &GLYPHS[(i - 0x20) as usize]
    } else {
        &GLYPHS[('?' as u32 - 0x20) as usize]
    }
}

/// Draws `s` with its top-left corner at (x, y) into a WIDTH×HEIGHT RGB8 buffer, clipped.
pub(crate) fn draw_text(buf: &mut [u8], x: i32, y: i32, s: &str, rgb: (u8, u8, u8)) {
    let (w, h) = (WIDTH as i32, HEIGHT as i32);
    for (k, c) in s.chars().enumerate() {
        let g = glyph(c);
        let cx = x + 6 * SCALE * k as i32;
        for (row, bits) in g.iter().enumerate() {
            for col in 0..5 {
                if bits & (0b10000 >> col) == 0 {
                    continue;
                }
                for dy in 0..SCALE {
                    for dx in 0..SCALE {
                        let (px, py) = (cx + col * SCALE + dx, y + row as i32 * SCALE + dy);
                        if px >= 0 && px < w && py >= 0 && py < h {
                            let o = 3 * (py * w + px) as usize;
                            buf[o] = rgb.0;
                            buf[o + 1] = rgb.1;
                            buf[o + 2] = rgb.2;
                        }
                    }
                }
            }
        }
    }
}

/// 5×7 glyphs (+ 2 descender rows) for ASCII 0x20..=0x7E, one byte per row, bit 4 = leftmost
/// column.
const GLYPHS: [[u8; 9]; 95] = [
    [
        0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // ' '
    [
        0b00100, 0b00100, 0b00100, 0b00100, 0b00000, 0b00000, 0b00100, 0b00000, 0b00000,
    ], // '!'
    [
        0b01010, 0b01010, 0b01010, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '"'
    [
        0b01010, 0b01010, 0b11111, 0b01010, 0b11111, 0b01010, 0b01010, 0b00000, 0b00000,
    ], // '#'
    [
        0b00100, 0b01111, 0b10100, 0b01110, 0b00101, 0b11110, 0b00100, 0b00000, 0b00000,
    ], // '$'
    [
        0b11000, 0b11001, 0b00010, 0b00100, 0b01000, 0b10011, 0b00011, 0b00000, 0b00000,
    ], // '%'
    [
        0b01100, 0b10010, 0b10100, 0b01000, 0b10101, 0b10010, 0b01101, 0b00000, 0b00000,
    ], // '&'
    [
        0b01100, 0b00100, 0b01000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '\''
    [
        0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010, 0b00000, 0b00000,
    ], // '('
    [
        0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000, 0b00000, 0b00000,
    ], // ')'
    [
        0b00000, 0b00100, 0b10101, 0b01110, 0b10101, 0b00100, 0b00000, 0b00000, 0b00000,
    ], // '*'
    [
        0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000, 0b00000, 0b00000,
    ], // '+'
    [
        0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b00100, 0b01000, 0b00000, 0b00000,
    ], // ','
    [
        0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '-'
    [
        0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100, 0b00000, 0b00000,
    ], // '.'
    [
        0b00000, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b00000, 0b00000, 0b00000,
    ], // '/'
    [
        0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // '0'
    [
        0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110, 0b00000, 0b00000,
    ], // '1'
    [
        0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111, 0b00000, 0b00000,
    ], // '2'
    [
        0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // '3'
    [
        0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010, 0b00000, 0b00000,
    ], // '4'
    [
        0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // '5'
    [
        0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // '6'
    [
        0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00000, 0b00000,
    ], // '7'
    [
        0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // '8'
    [
        0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100, 0b00000, 0b00000,
    ], // '9'
    [
        0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b01100, 0b00000, 0b00000, 0b00000,
    ], // ':'
    [
        0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b00100, 0b01000, 0b00000, 0b00000,
    ], // ';'
    [
        0b00010, 0b00100, 0b01000, 0b10000, 0b01000, 0b00100, 0b00010, 0b00000, 0b00000,
    ], // '<'
    [
        0b00000, 0b00000, 0b11111, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '='
    [
        0b01000, 0b00100, 0b00010, 0b00001, 0b00010, 0b00100, 0b01000, 0b00000, 0b00000,
    ], // '>'
    [
        0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b00000, 0b00100, 0b00000, 0b00000,
    ], // '?'
    [
        0b01110, 0b10001, 0b00001, 0b01101, 0b10101, 0b10101, 0b01110, 0b00000, 0b00000,
    ], // '@'
    [
        0b01110, 0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'A'
    [
        0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110, 0b00000, 0b00000,
    ], // 'B'
    [
        0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // 'C'
    [
        0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100, 0b00000, 0b00000,
    ], // 'D'
    [
        0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111, 0b00000, 0b00000,
    ], // 'E'
    [
        0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000, 0b00000, 0b00000,
    ], // 'F'
    [
        0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111, 0b00000, 0b00000,
    ], // 'G'
    [
        0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'H'
    [
        0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110, 0b00000, 0b00000,
    ], // 'I'
    [
        0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100, 0b00000, 0b00000,
    ], // 'J'
    [
        0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001, 0b00000, 0b00000,
    ], // 'K'
    [
        0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111, 0b00000, 0b00000,
    ], // 'L'
    [
        0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'M'
    [
        0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'N'
    [
        0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // 'O'
    [
        0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000, 0b00000, 0b00000,
    ], // 'P'
    [
        0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101, 0b00000, 0b00000,
    ], // 'Q'
    [
        0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001, 0b00000, 0b00000,
    ], // 'R'
    [
        0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110, 0b00000, 0b00000,
    ], // 'S'
    [
        0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00000, 0b00000,
    ], // 'T'
    [
        0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // 'U'
    [
        0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00000, 0b00000,
    ], // 'V'
    [
        0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010, 0b00000, 0b00000,
    ], // 'W'
    [
        0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'X'
    [
        0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100, 0b00000, 0b00000,
    ], // 'Y'
    [
        0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111, 0b00000, 0b00000,
    ], // 'Z'
    [
        0b01110, 0b01000, 0b01000, 0b01000, 0b01000, 0b01000, 0b01110, 0b00000, 0b00000,
    ], // '['
    [
        0b00000, 0b10000, 0b01000, 0b00100, 0b00010, 0b00001, 0b00000, 0b00000, 0b00000,
    ], // '\\'
    [
        0b01110, 0b00010, 0b00010, 0b00010, 0b00010, 0b00010, 0b01110, 0b00000, 0b00000,
    ], // ']'
    [
        0b00100, 0b01010, 0b10001, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '^'
    [
        0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000,
    ], // '_'
    [
        0b01000, 0b00100, 0b00010, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '`'
    [
        0b00000, 0b00000, 0b01110, 0b00001, 0b01111, 0b10001, 0b01111, 0b00000, 0b00000,
    ], // 'a'
    [
        0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b11110, 0b00000, 0b00000,
    ], // 'b'
    [
        0b00000, 0b00000, 0b01110, 0b10000, 0b10000, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // 'c'
    [
        0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10001, 0b01111, 0b00000, 0b00000,
    ], // 'd'
    [
        0b00000, 0b00000, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110, 0b00000, 0b00000,
    ], // 'e'
    [
        0b00110, 0b01001, 0b01000, 0b11100, 0b01000, 0b01000, 0b01000, 0b00000, 0b00000,
    ], // 'f'
    [
        0b00000, 0b00000, 0b01111, 0b10001, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110,
    ], // 'g'
    [
        0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'h'
    [
        0b00100, 0b00000, 0b01100, 0b00100, 0b00100, 0b00100, 0b01110, 0b00000, 0b00000,
    ], // 'i'
    [
        0b00010, 0b00000, 0b00110, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100,
    ], // 'j'
    [
        0b10000, 0b10000, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b00000, 0b00000,
    ], // 'k'
    [
        0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110, 0b00000, 0b00000,
    ], // 'l'
    [
        0b00000, 0b00000, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'm'
    [
        0b00000, 0b00000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001, 0b00000, 0b00000,
    ], // 'n'
    [
        0b00000, 0b00000, 0b01110, 0b10001, 0b10001, 0b10001, 0b01110, 0b00000, 0b00000,
    ], // 'o'
    [
        0b00000, 0b00000, 0b11110, 0b10001, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000,
    ], // 'p'
    [
        0b00000, 0b00000, 0b01111, 0b10001, 0b10001, 0b10001, 0b01111, 0b00001, 0b00001,
    ], // 'q'
    [
        0b00000, 0b00000, 0b10110, 0b11001, 0b10000, 0b10000, 0b10000, 0b00000, 0b00000,
    ], // 'r'
    [
        0b00000, 0b00000, 0b01110, 0b10000, 0b01110, 0b00001, 0b11110, 0b00000, 0b00000,
    ], // 's'
    [
        0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110, 0b00000, 0b00000,
    ], // 't'
    [
        0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101, 0b00000, 0b00000,
    ], // 'u'
    [
        0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00000, 0b00000,
    ], // 'v'
    [
        0b00000, 0b00000, 0b10001, 0b10001, 0b10101, 0b10101, 0b01010, 0b00000, 0b00000,
    ], // 'w'
    [
        0b00000, 0b00000, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b00000, 0b00000,
    ], // 'x'
    [
        0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110,
    ], // 'y'
    [
        0b00000, 0b00000, 0b11111, 0b00010, 0b00100, 0b01000, 0b11111, 0b00000, 0b00000,
    ], // 'z'
    [
        0b00010, 0b00100, 0b00100, 0b01000, 0b00100, 0b00100, 0b00010, 0b00000, 0b00000,
    ], // '{'
    [
        0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00000, 0b00000,
    ], // '|'
    [
        0b01000, 0b00100, 0b00100, 0b00010, 0b00100, 0b00100, 0b01000, 0b00000, 0b00000,
    ], // '}'
    [
        0b00000, 0b00000, 0b01000, 0b10101, 0b00010, 0b00000, 0b00000, 0b00000, 0b00000,
    ], // '~'
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_plot_nice_ticks() {
        let t = nice_ticks(0.0, 40.0, 10);
        assert_eq!(t.step, 5.0);
        assert_eq!(t.values.len(), 9);
        let t = nice_ticks(-1.05, 1.05, 8);
        assert_eq!(t.step, 0.5);
        assert_eq!(t.values, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
    }

    #[test]
    fn test_plot_format_tick() {
        assert_eq!(format_tick(10.0, 5.0), "10");
        assert_eq!(format_tick(-0.5, 0.5), "-0.5");
        assert_eq!(format_tick(1e-17, 0.2), "0.0");
        assert_eq!(format_tick(0.0015, 0.0005), "0.0015");
        assert_eq!(format_tick(2.5e6, 5e5), "2.5e6");
        assert_eq!(format_tick(3e-6, 1e-6), "3e-6");
    }

    /// A log-y plot of values over twelve decades (a zero and a negative among them) is drawn:
    /// the lowest points sit on the floor LOG_DECADES under the largest, and the same values
    /// drawn on the linear axis differ (the small ones are visible only on the log axis).
    #[test]
    fn test_plot_log_y_floor() {
        let t: Vec<f64> = (0..13).map(|k| k as f64).collect();
        let v: Vec<f64> = (0..13)
            .map(|k| {
                if k == 3 {
                    0.0
                } else if k == 4 {
                    -1.0
                } else {
                    10f64.powi(-k)
                }
            })
            .collect();
        let log = png_bytes_log_y("log", "x", &t, &[("v".into(), v.clone())]).unwrap();
        assert_eq!(&log[..8], b"\x89PNG\r\n\x1a\n");
        assert_ne!(log, png_bytes("log", "x", &t, &[("v".into(), v)]).unwrap());
        assert!(png_bytes_log_y("empty", "x", &t, &[("v".into(), vec![0.0; 13])]).is_ok());
    }

    #[test]
    fn test_plot_font_covers_ascii() {
        // Every printable ASCII glyph except space has ink; '?' stands in for the rest.
        for c in 0x21u8..=0x7E {
            assert!(
                glyph(c as char).iter().any(|r| *r != 0),
                "glyph {:?} is blank",
                c as char
            );
        }
        assert_eq!(glyph('é'), glyph('?'));
        assert_eq!(text_width("ab"), 11 * SCALE);
    }

    #[test]
    fn test_plot_render_draws_series_colour_and_text() {
        let t: Vec<f64> = (0..500).map(|i| i as f64 * 0.1).collect();
        let z: Vec<f64> = t.iter().map(|t| (-0.1 * t).exp() * t.cos()).collect();
        let buf = render("decay", "time (s)", &t, &[("sphere.z".into(), z)]).unwrap();
        let (r, g, b) = COLOURS[0];
        let n = buf
            .chunks(3)
            .filter(|p| p[0] == r && p[1] == g && p[2] == b)
            .count();
        assert!(n > 1000, "only {n} pixels of the series colour");
        // The title's ink is at the top centre.
        let dark = (0..30)
            .flat_map(|y| (400..600).map(move |x| (x, y)))
            .filter(|(x, y)| buf[3 * (y * WIDTH as usize + x)] == 20)
            .count();
        assert!(dark > 20, "no title ink: {dark}");
    }

    #[test]
    fn test_plot_rejects_length_mismatch() {
        let e = render("x", "t", &[0.0, 1.0], &[("a".into(), vec![1.0])]).unwrap_err();
        assert!(
            e.contains("`a`") && e.contains("1 values for 2 times"),
            "{e}"
        );
    }
}
