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

/// One panel: its caption, axes over `x` × `y` and the mesh with `x_desc`.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
) -> Result<Panel2d<'a, DB>, Error>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FAMILY, 14))
        .margin(8)
        .x_label_area_size(28)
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
        let mut chart = panel(area, &p.title, 0.0..t_end, y0..y1, "t [s]")?;
        for st in &v.stages {
            let line = [(st.start_s, y0), (st.start_s, y1)];
            chart.draw_series(LineSeries::new(line, COLOURS[5].mix(0.4))).map_err(plot_error)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    st.phase.name(),
                    (st.start_s, y1),
                    (FAMILY, 10).into_font().color(&COLOURS[5]),
                )))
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
        let mut chart = panel(area, &caption, x0..x1, 0.0..100.0, "strip length L_e [cm]")?;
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
        let eq15 = r.eq15_strip_length_cm;
        chart
            .draw_series(DashedLineSeries::new(
                [(eq15, 0.0), (eq15, 100.0)],
                6,
                4,
                COLOURS[5].into(),
            ))
            .map_err(plot_error)?
            .label("Eq. 15")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], COLOURS[5]));
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present().map_err(plot_error)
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
