//! Line charts as SVG or PNG (plotters, pure Rust, with an embedded DejaVu
//! Sans font: no system font libraries).

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        // The font is embedded at build time: failing to parse it is a build defect.
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font does not parse"));
    });
}

/// One line of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y) in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Draw markers at the points too.
    pub markers: bool,
    /// Draw the line dashed (a trace that runs on top of another, so that
    /// both stay visible where they coincide).
    pub dashed: bool,
}

/// A chart: title, axis labels with units, lines, and reference lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title (the limit used, the case).
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal reference lines (label, y).
    pub h_lines: Vec<(String, f64)>,
    /// Vertical reference lines (label, x).
    pub v_lines: Vec<(String, f64)>,
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let d = hi.abs().max(1.0) * 0.05;
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The Okabe–Ito colour-blind-safe palette (without its yellow, too faint
/// on white), in order of use.
const PALETTE: [(u8, u8, u8); 7] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
];

fn colour(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// A tick label with the decimals the axis span needs (no `-0.0`, no
/// `40.0` on an axis of tens).
fn tick(v: f64, span: f64) -> String {
    let step = span.abs().max(1e-300) / 10.0;
    let decimals = (-step.log10().floor()).clamp(0.0, 9.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        s
    }
}

/// The most legend entries drawn; beyond, the last line says how many
/// more series there are.
pub const MAX_LEGEND: usize = 10;

/// One legend entry: label, colour, dashed or not.
struct Entry {
    label: String,
    color: RGBAColor,
    dashed: bool,
}

/// A tick label of a log10 axis position `v`: the value 10^v with two
/// significant digits (`0.01`, `0.032`, `2.5e-5`).
fn log_tick(v: f64) -> String {
    let x = 10f64.powf(v);
    if (1e-3..1e4).contains(&x) {
        let digits = (1.0 - x.log10().floor()).max(0.0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.1e}")
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    c: &Chart,
    log: bool,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1) = range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(c.v_lines.iter().map(|v| v.1)),
    );
    let (y0, y1) = range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(c.h_lines.iter().map(|h| h.1)),
    );
    let mut entries: Vec<Entry> = Vec::new();
    for (i, s) in c.series.iter().enumerate() {
        if !s.label.is_empty() {
            entries.push(Entry {
                label: s.label.clone(),
                color: colour(i).to_rgba(),
                dashed: s.dashed,
            });
        }
    }
    let h_style = |i: usize| {
        if i == 0 {
            RGBColor(60, 60, 60).to_rgba()
        } else {
            colour(i + 3).to_rgba()
        }
    };
    for (i, (label, _)) in c.h_lines.iter().enumerate() {
        entries.push(Entry {
            label: label.clone(),
            color: h_style(i),
            dashed: true,
        });
    }
    for (label, _) in &c.v_lines {
        entries.push(Entry {
            label: label.clone(),
            color: RGBColor(120, 120, 120).to_rgba(),
            dashed: true,
        });
    }
    // The legend goes in its own column to the right of the plot, so that
    // it never covers data.
    let (w, _) = root.dim_in_pixel();
    let legend_w = if entries.is_empty() {
        0
    } else {
        270.min(w / 3)
    };
    let (plot_area, legend_area) = root.split_horizontally(w - legend_w);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&c.title, ("sans-serif", 21))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|v| if log { log_tick(*v) } else { tick(*v, x1 - x0) })
        .y_label_formatter(&|v| if log { log_tick(*v) } else { tick(*v, y1 - y0) })
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, s) in c.series.iter().enumerate() {
        let color = colour(i).to_rgba();
        if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    8,
                    6,
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        }
        if s.markers {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|e| e.to_string())?;
        }
    }
    for (i, (_, y)) in c.h_lines.iter().enumerate() {
        let style = h_style(i).stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(vec![(x0, *y), (x1, *y)], 8, 5, style))
            .map_err(|e| e.to_string())?;
    }
    for (_, x) in &c.v_lines {
        let style = RGBColor(120, 120, 120).stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(vec![(*x, y0), (*x, y1)], 8, 5, style))
            .map_err(|e| e.to_string())?;
    }
    let shown = if entries.len() > MAX_LEGEND {
        MAX_LEGEND - 1
    } else {
        entries.len()
    };
    let top = 50;
    for (k, e) in entries.iter().take(shown).enumerate() {
        let y = top + 22 * k as i32;
        let style = e.color.stroke_width(2);
        if e.dashed {
            for (a, b) in [(4, 11), (15, 22), (26, 32)] {
                legend_area
                    .draw(&PathElement::new(vec![(a, y), (b, y)], style))
                    .map_err(|e| e.to_string())?;
            }
        } else {
            legend_area
                .draw(&PathElement::new(vec![(4, y), (32, y)], style))
                .map_err(|e| e.to_string())?;
        }
        legend_area
            .draw(&Text::new(e.label.clone(), (40, y - 7), ("sans-serif", 14)))
            .map_err(|e| e.to_string())?;
    }
    if entries.len() > shown {
        let y = top + 22 * shown as i32;
        legend_area
            .draw(&Text::new(
                format!("… and {} more series", entries.len() - shown),
                (4, y - 7),
                ("sans-serif", 14),
            ))
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// The chart as an SVG document.
pub fn svg_string(c: &Chart, size: (u32, u32)) -> Result<String> {
    register_font();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw(root, c, false).map_err(|e| Error::Model(format!("chart: {e}")))?;
    }
    Ok(s)
}

/// The chart with logarithmic axes as an SVG document: points, reference
/// lines and ticks on log10 scales (non-positive values dropped).
pub fn svg_string_log(c: &Chart, size: (u32, u32)) -> Result<String> {
    register_font();
    let l = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    let logged = Chart {
        title: c.title.clone(),
        x_label: c.x_label.clone(),
        y_label: c.y_label.clone(),
        series: c
            .series
            .iter()
            .map(|s| Series {
                label: s.label.clone(),
                points: s
                    .points
                    .iter()
                    .map(|&(x, y)| (l(x), l(y)))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect(),
                markers: s.markers,
                dashed: s.dashed,
            })
            .collect(),
        h_lines: c.h_lines.iter().map(|(n, y)| (n.clone(), l(*y))).collect(),
        v_lines: c.v_lines.iter().map(|(n, x)| (n.clone(), l(*x))).collect(),
    };
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw(root, &logged, true).map_err(|e| Error::Model(format!("chart: {e}")))?;
    }
    Ok(s)
}

/// Writes the chart to `path` as SVG or PNG (by extension), atomically.
pub fn write_chart(path: &Path, c: &Chart) -> Result<()> {
    write_svg_or_png(path, svg_string(c, (900, 560))?)
}

/// Writes the chart with logarithmic axes (see [`svg_string_log`]).
pub fn write_chart_log(path: &Path, c: &Chart) -> Result<()> {
    write_svg_or_png(path, svg_string_log(c, (900, 560))?)
}

/// Checks, before any work, that `path` names a chart file (.svg or .png)
/// that can be written; `key` names the option.
pub fn check_chart_path(key: &str, path: &Path) -> Result<()> {
    if !matches!(crate::io::extension(path).as_str(), "svg" | "png") {
        return Err(Error::invalid(
            key,
            format!("{} must end in .svg or .png", path.display()),
        ));
    }
    crate::io::check_output_path(key, path)
}

fn write_svg_or_png(path: &Path, svg: String) -> Result<()> {
    match crate::io::extension(path).as_str() {
        "svg" => crate::io::write_atomic(path, |w| w.write_all(svg.as_bytes())),
        "png" => {
            let png = png_bytes(&svg)?;
            crate::io::write_atomic(path, |w| w.write_all(&png))
        }
        _ => Err(Error::file(path, "a chart is written as .svg or .png")),
    }
}

/// The embedded font, for the SVG rasteriser.
fn font_db() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    static DB: std::sync::OnceLock<std::sync::Arc<resvg::usvg::fontdb::Database>> =
        std::sync::OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(include_bytes!("../../assets/fonts/DejaVuSans.ttf").to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        std::sync::Arc::new(db)
    })
    .clone()
}

/// Rasterises an SVG document to PNG at twice its size (print sharpness)
/// with resvg and the embedded font, so that the PNG is the SVG typeset.
pub fn png_bytes(svg: &str) -> Result<Vec<u8>> {
    let opt = resvg::usvg::Options {
        fontdb: font_db(),
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &opt)
        .map_err(|e| Error::Model(format!("chart SVG: {e}")))?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * 2.0).round() as u32,
        (size.height() * 2.0).round() as u32,
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w.max(1), h.max(1))
        .ok_or_else(|| Error::Model("chart: cannot allocate the PNG".into()))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(2.0, 2.0),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| Error::Model(format!("PNG encoding: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every text of a chart (title, axis names, ticks, legend) is at least
    /// 11 px in the SVG, which the pages show at its own size (100 %).
    #[test]
    fn chart_text_is_at_least_11_px() {
        let chart = Chart {
            title: "Tire forces".into(),
            x_label: "time (s)".into(),
            y_label: "tire force (kN)".into(),
            series: vec![Series {
                label: "front tire".into(),
                points: vec![(0.0, 1.0), (1.0, 2.0)],
                markers: false,
                dashed: true,
            }],
            h_lines: vec![("static".into(), 1.5)],
            v_lines: vec![("joint".into(), 0.5)],
        };
        let svg = svg_string(&chart, (860, 420)).unwrap();
        let sizes: Vec<f64> = svg
            .split("font-size=\"")
            .skip(1)
            .map(|s| s.split('"').next().unwrap().parse().unwrap())
            .collect();
        assert!(sizes.len() > 10, "{} texts", sizes.len());
        let least = sizes.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(least >= 11.0, "the smallest text is {least} px");
    }

    #[test]
    fn log_ticks_are_the_values() {
        assert_eq!(log_tick(-2.0), "0.010");
        assert_eq!(log_tick(0.0), "1.0");
        assert_eq!(log_tick(-1.5), "0.032");
        assert_eq!(log_tick(-6.0), "1.0e-6");
    }

    #[test]
    fn ticks_have_the_precision_the_span_needs() {
        assert_eq!(tick(40.0, 80.0), "40");
        assert_eq!(tick(100.0, 800.0), "100");
        assert_eq!(tick(-0.0001, 2.0), "0");
        assert_eq!(tick(0.25, 1.0), "0.2");
        assert_eq!(tick(0.327, 0.1), "0.33");
        assert_eq!(tick(38.12, 20.0), "38");
    }

    #[test]
    fn many_series_keep_their_ticks_and_a_capped_legend() {
        let chart = Chart {
            title: "MTVV vs speed".into(),
            x_label: "speed (km/h)".into(),
            y_label: "MTVV (m/s²)".into(),
            series: (0..100)
                .map(|i| Series {
                    label: format!("L' = {i} m"),
                    points: vec![(40.0, 0.1 + 0.001 * i as f64), (120.0, 0.6)],
                    markers: true,
                    dashed: false,
                })
                .collect(),
            h_lines: vec![("limit 1 m/s²".into(), 1.0)],
            ..Chart::default()
        };
        let svg = svg_string(&chart, (900, 560)).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let texts: Vec<String> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_string())
            .collect();
        let legend = texts.iter().filter(|t| t.starts_with("L' = ")).count();
        assert_eq!(legend, MAX_LEGEND - 1, "legend entries: {texts:?}");
        assert!(
            texts.iter().any(|t| t == "… and 92 more series"),
            "{texts:?}"
        );
        for tick in ["40", "80", "120"] {
            assert!(
                texts.iter().any(|t| t == tick),
                "tick {tick} missing: {texts:?}"
            );
        }
    }

    #[test]
    fn png_is_the_svg_at_twice_its_size_with_text() {
        let chart = Chart {
            title: "running RMS 0.318 m/s²".into(),
            x_label: "time (s)".into(),
            y_label: "a (m/s²)".into(),
            series: vec![Series {
                label: "front tire".into(),
                points: (0..50)
                    .map(|i| (i as f64 * 0.1, (i as f64 * 0.3).sin()))
                    .collect(),
                markers: false,
                dashed: false,
            }],
            ..Chart::default()
        };
        let svg = svg_string(&chart, (900, 560)).unwrap();
        assert!(svg.contains("width=\"900\"") && svg.contains("height=\"560\""));
        let png = png_bytes(&svg).unwrap();
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!((img.width(), img.height()), (1800, 1120));
        // The title band (top 50 px at 2×) holds dark text pixels, not only white.
        let dark = (0..img.width())
            .flat_map(|x| (0..50).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c < 100))
            .count();
        assert!(dark > 200, "title text has {dark} dark pixels");
    }
}
