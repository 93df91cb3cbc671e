//! Static figures for papers: the run's time plots and the sweep's success-rate curves, as SVG
//! or PNG, drawn with plotters and the DejaVu Sans font shipped in `assets/` (its licence is
//! `assets/LICENSE-DejaVu`), so no system font is needed.

use crate::{Error, RunView, SweepView};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::sync::Once;

/// The shipped font (DejaVu Sans, Bitstream Vera licence).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";
/// Size of one panel \[px\].
const PANEL: (u32, u32) = (900, 260);
const COLOURS: [RGBColor; 6] = [
    RGBColor(9, 105, 218),
    RGBColor(207, 34, 46),
    RGBColor(26, 127, 55),
    RGBColor(191, 135, 0),
    RGBColor(130, 80, 223),
    RGBColor(87, 96, 106),
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the shipped DejaVu Sans parses (tested)"));
    });
}

fn plot_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> Error {
    Error::Plot(e.to_string())
}

/// One time plot: its title and named series over `t`.
struct Panel<'a> {
    title: String,
    t: &'a [f64],
    series: Vec<(String, &'a [f64])>,
}

fn run_panels(v: &RunView) -> Vec<Panel<'_>> {
    let s = &v.series;
    let mut forces = Vec::new();
    for (k, name) in v.setup.pad_names.iter().enumerate() {
        forces.push((format!("N {name}"), s.pad_normal_n[k].as_slice()));
        forces.push((format!("T {name}"), s.pad_tangential_n[k].as_slice()));
    }
    vec![
        Panel { title: "pad forces on the cloth [N]".into(), t: &s.t_s, series: forces },
        Panel {
            title: "peak height above the floor [mm]".into(),
            t: &s.t_s,
            series: vec![("peak".into(), &s.peak_height_mm)],
        },
        Panel {
            title: "end displacement along x since the start [mm]".into(),
            t: &s.t_s,
            series: vec![
                ("left end".into(), &s.end_left_mm),
                ("right end".into(), &s.end_right_mm),
            ],
        },
        Panel {
            title: "energy [mJ]".into(),
            t: &s.t_s,
            series: vec![
                ("gravity".into(), &s.gravity_mj),
                ("elastic".into(), &s.elastic_mj),
                ("kinetic".into(), &s.kinetic_mj),
            ],
        },
    ]
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.1 };
    (lo - pad, hi + pad)
}

/// A panel's chart over `x` × `y`, its mesh drawn.
type Panel2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Fills `root`, writes `title` on its top strip and splits the rest into `panels` rows.
fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: usize,
) -> Result<Vec<DrawingArea<DB, Shift>>, Error>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_error)?;
    let (top, rest) = root.split_vertically(30);
    top.draw_text(title, &(FAMILY, 16).into_font().color(&BLACK), (10, 8)).map_err(plot_error)?;
    Ok(rest.split_evenly((panels.max(1), 1)))
}

/// Height of a panel's x-axis band \[px\]: the tick labels and, below them, the axis's name
/// (28 px let the name touch the tick labels).
const X_LABEL_AREA_PX: u32 = 34;

/// A panel's area below its caption.
fn captioned<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
) -> Result<DrawingArea<DB, Shift>, Error>
where
    DB::ErrorType: 'static,
{
    area.margin(8, 0, 0, 0).titled(caption, (FAMILY, 14)).map_err(plot_error)
}

/// One panel on its [`captioned`] area: `band` pixels between the caption and the plot (for
/// labels), axes over `x` × `y` and the mesh with `x_desc`.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    band: u32,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
) -> Result<Panel2d<'a, DB>, Error>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_top(band)
        .x_label_area_size(X_LABEL_AREA_PX)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .label_style((FAMILY, 11))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}

/// The panel's legend of its labelled series, at `position`.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Panel2d<'a, DB>,
    position: SeriesLabelPosition,
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FAMILY, 11))
        .background_style(WHITE.mix(0.85))
        .border_style(COLOURS[5])
        .draw()
        .map_err(plot_error)
}

fn draw_run<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, v: &RunView) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let panels = run_panels(v);
    let areas = titled(root, &v.title, panels.len())?;
    let t_end = v.series.t_s.last().copied().unwrap_or(1.0);
    for (p, area) in panels.iter().zip(&areas) {
        let (y0, y1) = range(p.series.iter().flat_map(|(_, s)| s.iter().copied()));
        let area = captioned(area, &p.title)?;
        let mut chart = panel(&area, 0, 0.0..t_end, y0..y1, "t [s]")?;
        // Each stage's name at the top of the plot, right of its start; a short stage's name
        // (an opening) stacks below its neighbour's rather than over it.
        let font = (FAMILY, STAGE_FONT_PX).into_font().color(&COLOURS[5]);
        let mut spans = Vec::with_capacity(v.stages.len());
        for st in &v.stages {
            let (w, _) = area.estimate_text_size(st.phase.name(), &font).map_err(plot_error)?;
            let x = chart.backend_coord(&(st.start_s, y1)).0;
            spans.push([x, x + w as i32]);
        }
        for (st, row) in v.stages.iter().zip(label_rows(&spans, MARK_GAP_PX)) {
            let line = [(st.start_s, y0), (st.start_s, y1)];
            chart.draw_series(LineSeries::new(line, COLOURS[5].mix(0.4))).map_err(plot_error)?;
            let below = (STAGE_FONT_PX + 2) as i32 * row as i32;
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((st.start_s, y1))
                        + Text::new(st.phase.name(), (0, below), font.clone()),
                ))
                .map_err(plot_error)?;
        }
        for (k, (name, s)) in p.series.iter().enumerate() {
            let c = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    p.t.iter().copied().zip(s.iter().copied()),
                    c.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(plot_error)
}

fn draw_sweep<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, v: &SweepView) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let areas = titled(root, &v.title, v.rows.len())?;
    for (r, area) in v.rows.iter().zip(&areas) {
        let lens = r
            .cells
            .iter()
            .map(|c| c.strip_length_cm)
            .chain(r.paper.iter().map(|p| p.strip_length_cm))
            .chain([r.eq15_strip_length_cm]);
        let (x0, x1) = range(lens);
        let caption =
            format!("{}, L = {} cm, l = {} cm: success [%]", r.fabric, r.pinch_length_cm, r.l_cm);
        let marks = sweep_marks(r);
        let band = MARK_ROW_PX * marks.len() as u32;
        let area = captioned(area, &caption)?;
        let mut chart = panel(&area, band, x0..x1, 0.0..100.0, "strip length L_e [cm]")?;
        let ran: Vec<_> = r
            .cells
            .iter()
            .filter_map(|c| Some((c.strip_length_cm, c.success_rate?, c.ci95?)))
            .collect();
        let band: Vec<(f64, f64)> = ran
            .iter()
            .map(|&(x, _, ci)| (x, 100.0 * ci[1]))
            .chain(ran.iter().rev().map(|&(x, _, ci)| (x, 100.0 * ci[0])))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(band, COLOURS[0].mix(0.15))))
            .map_err(plot_error)?;
        let sim: Vec<(f64, f64)> = ran.iter().map(|&(x, p, _)| (x, 100.0 * p)).collect();
        chart
            .draw_series(LineSeries::new(sim.iter().copied(), COLOURS[0].stroke_width(2)))
            .map_err(plot_error)?
            .label("simulated (95 % CI)")
            .legend(|(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], COLOURS[0].stroke_width(2))
            });
        chart
            .draw_series(sim.iter().map(|&p| Circle::new(p, 4, COLOURS[0].filled())))
            .map_err(plot_error)?;
        if !r.paper.is_empty() {
            chart
                .draw_series(r.paper.iter().map(|p| {
                    let at = (p.strip_length_cm, 100.0 * p.success_rate);
                    EmptyElement::at(at) + Rectangle::new([(-4, -4), (4, 4)], COLOURS[1].filled())
                }))
                .map_err(plot_error)?
                .label("paper, Table 2")
                .legend(|(x, y)| {
                    Rectangle::new([(x + 4, y - 4), (x + 12, y + 4)], COLOURS[1].filled())
                });
        }
        for m in &marks {
            chart
                .draw_series(DashedLineSeries::new(
                    [(m.x_cm, 0.0), (m.x_cm, 100.0)],
                    6,
                    4,
                    m.colour.into(),
                ))
                .map_err(plot_error)?;
        }
        draw_mark_labels(&area, &chart, &marks)?;
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present().map_err(plot_error)
}

/// Height of one row of mark labels above a sweep panel \[px\]: the label font's 11 px and a
/// gap.
const MARK_ROW_PX: u32 = 14;
/// Least horizontal gap between two labels in one row \[px\].
const MARK_GAP_PX: i32 = 4;
/// The mark labels' font size \[px\].
const MARK_FONT_PX: u32 = 11;
/// The run panels' stage names' font size \[px\].
const STAGE_FONT_PX: u32 = 10;

/// A vertical line across a sweep panel at a strip length, with its label.
struct Mark {
    x_cm: f64,
    label: &'static str,
    colour: RGBColor,
}

/// A sweep row's marks: the Eq. 15 length and, where the range brackets it, the simulated 50 %
/// length.
fn sweep_marks(r: &crate::SweepRowView) -> Vec<Mark> {
    let mut marks =
        vec![Mark { x_cm: r.eq15_strip_length_cm, label: "Eq. 15", colour: COLOURS[5] }];
    if let Some(x) = r.threshold_strip_length_cm {
        marks.push(Mark { x_cm: x, label: "50 %", colour: COLOURS[0] });
    }
    marks
}

/// Rows for labels that must not overlap: each span `[x0, x1]` (pixels) goes to the lowest row
/// in which it keeps `gap` pixels from every span already there, in order of `x0`. Returns the
/// rows in input order.
fn label_rows(spans: &[[i32; 2]], gap: i32) -> Vec<usize> {
    let mut order: Vec<usize> = (0..spans.len()).collect();
    order.sort_by_key(|&k| spans[k][0]);
    let mut rows: Vec<Vec<[i32; 2]>> = Vec::new();
    let mut out = vec![0; spans.len()];
    for k in order {
        let [a, b] = spans[k];
        let clear = |row: &Vec<[i32; 2]>| row.iter().all(|&[c, d]| a >= d + gap || c >= b + gap);
        let r = rows.iter().position(clear).unwrap_or(rows.len());
        if r == rows.len() {
            rows.push(Vec::new());
        }
        rows[r].push(spans[k]);
        out[k] = r;
    }
    out
}

/// The marks' labels in the band above the plot, right of their line (left where that would
/// leave the plot), stacked upwards where two would overlap: widths measured in the shipped
/// font, positions in the panel's pixels.
fn draw_mark_labels<'a, DB: DrawingBackend + 'a>(
    area: &DrawingArea<DB, Shift>,
    chart: &Panel2d<'a, DB>,
    marks: &[Mark],
) -> Result<(), Error>
where
    DB::ErrorType: 'static,
{
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let base = area.get_base_pixel();
    let mut spans = Vec::with_capacity(marks.len());
    for m in marks {
        let font = (FAMILY, MARK_FONT_PX).into_font().color(&m.colour);
        let (w, _) = area.estimate_text_size(m.label, &font).map_err(plot_error)?;
        let (w, line) = (w as i32, chart.backend_coord(&(m.x_cm, 100.0)).0 - base.0);
        let right = line + 3;
        let x = if right + w <= xs.end - base.0 { right } else { line - 3 - w };
        spans.push([x, x + w]);
    }
    let top = ys.start - base.1;
    for ((m, span), row) in marks.iter().zip(&spans).zip(label_rows(&spans, MARK_GAP_PX)) {
        let y = top - (MARK_ROW_PX * (row as u32 + 1)) as i32;
        let style = (FAMILY, MARK_FONT_PX).into_font().color(&m.colour);
        area.draw_text(m.label, &style, (span[0], y)).map_err(plot_error)?;
    }
    Ok(())
}

/// The figure size for `panels` stacked panels \[px\].
fn size(panels: usize) -> (u32, u32) {
    (PANEL.0, 30 + PANEL.1 * panels.max(1) as u32)
}

fn svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), Error>,
) -> Result<String, Error> {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw(&root)?;
    }
    Ok(out)
}

fn png(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), Error>,
) -> Result<Vec<u8>, Error> {
    register_font();
    let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw(&root)?;
    }
    crate::encode::png_rgb(size.0, size.1, &rgb)
}

/// The run's time plots (pad forces, peak height, end displacement, energy) as an SVG.
pub fn run_svg(v: &RunView) -> Result<String, Error> {
    svg(size(4), |root| draw_run(root, v))
}

/// The run's time plots as a PNG.
pub fn run_png(v: &RunView) -> Result<Vec<u8>, Error> {
    png(size(4), |root| draw_run(root, v))
}

/// The sweep's success rate against strip length, one panel per row, as an SVG.
pub fn sweep_svg(v: &SweepView) -> Result<String, Error> {
    svg(size(v.rows.len()), |root| draw_sweep(root, v))
}

/// The sweep's success-rate panels as a PNG.
pub fn sweep_png(v: &SweepView) -> Result<Vec<u8>, Error> {
    png(size(v.rows.len()), |root| draw_sweep(root, v))
}

#[cfg(test)]
mod tests {
    use super::label_rows;

    #[test]
    fn labels_closer_than_their_widths_stack_and_others_share_a_row() {
        // Eq. 15 and 50 % at the same x, then 3 px apart: never in one row.
        assert_eq!(label_rows(&[[100, 140], [100, 130]], 4), vec![0, 1]);
        assert_eq!(label_rows(&[[103, 143], [100, 130]], 4), vec![1, 0]);
        // Far apart, or exactly the gap apart: one row.
        assert_eq!(label_rows(&[[100, 140], [300, 330]], 4), vec![0, 0]);
        assert_eq!(label_rows(&[[100, 140], [144, 170]], 4), vec![0, 0]);
        assert_eq!(label_rows(&[[100, 140], [143, 170]], 4), vec![0, 1]);
        // A third label goes to the lowest row it clears.
        assert_eq!(label_rows(&[[0, 40], [10, 50], [60, 90]], 4), vec![0, 1, 0]);
    }
}
