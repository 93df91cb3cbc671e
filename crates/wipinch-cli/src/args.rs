//! Value parsers for quantity flags: every quantity takes an explicit unit suffix.

use wipinch_mech::units::{Mu, ParseQuantityError, Quantity, parse_positive};

/// clap value parser for a strictly positive quantity with a unit (`6cm`, `0.5N`).
pub(crate) fn quantity<Q: Quantity + Send + Sync + 'static>(s: &str) -> Result<Q, String> {
    parse_positive::<Q>(s).map_err(|e| match e {
        ParseQuantityError::MissingUnit { .. } | ParseQuantityError::UnknownUnit { .. } => {
            e.to_string()
        }
        _ => format!("{e}, {} {} in {}", article(Q::KIND), Q::KIND, Q::allowed_units()),
    })
}

/// "a" or "an" before `word` (by its first letter: the quantities' names are plain English).
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" }
}

/// clap value parser for a quantity that may also be zero (`0gf`: an extra force that is off by
/// default), otherwise as [`quantity`].
pub(crate) fn quantity_or_zero<Q: Quantity + Send + Sync + 'static>(s: &str) -> Result<Q, String> {
    let is_zero = Q::UNITS
        .iter()
        .any(|(u, _)| s.trim().strip_suffix(u).is_some_and(|n| n.trim().parse::<f64>() == Ok(0.0)));
    if is_zero { Ok(Q::from_paper(0.0)) } else { quantity(s) }
}

/// clap value parser for a friction coefficient within its physical range ([`Mu::RANGE`]).
pub(crate) fn mu(s: &str) -> Result<Mu, String> {
    let (min, max) = Mu::RANGE;
    match s.trim().parse::<f64>() {
        Ok(v) if (min..=max).contains(&v) => Ok(Mu(v)),
        Ok(_) => Err(format!(
            "friction coefficient `{s}` must be a number greater than zero, between {min} and {max}"
        )),
        Err(_) => Err(format!("`{s}` is not a number (a friction coefficient, greater than zero)")),
    }
}

/// clap value parser for a fraction: `10%` or `0.1`, from 0 up to (not including) 1/3 (a
/// coefficient of variation that keeps every drawn factor `1 + cv·z`, |z| ≤ 3, positive).
/// The detector's safety margin δ on μ2, `0 ≤ δ ≤ MAX_MU2_SAFETY`.
pub(crate) fn mu2_safety(s: &str) -> Result<f64, String> {
    let max = wipinch_percept::MAX_MU2_SAFETY;
    match s.trim().parse::<f64>() {
        Ok(v) if (0.0..=max).contains(&v) => Ok(v),
        _ => Err(format!("`{s}` must be a number from 0 to {max}")),
    }
}

pub(crate) fn fraction(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (number, scale) = match t.strip_suffix('%') {
        Some(n) => (n.trim(), 0.01),
        None => (t, 1.0),
    };
    let v = number
        .parse::<f64>()
        .map_err(|_| format!("`{s}` is not a fraction (write `10%` or `0.1`)"))?
        * scale;
    if (0.0..1.0 / 3.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("`{s}` must be at least 0 and below 33.3 %"))
    }
}

/// A signed quantity with a unit (`-12cm`, `0deg`, `30mm`): the sign, then [`quantity_or_zero`].
pub(crate) fn signed<Q: Quantity + Send + Sync + 'static>(s: &str) -> Result<f64, String> {
    let t = s.trim();
    match t.strip_prefix('-') {
        Some(rest) => quantity_or_zero::<Q>(rest).map(|q| -q.paper()),
        None => quantity_or_zero::<Q>(t.strip_prefix('+').unwrap_or(t)).map(|q| q.paper()),
    }
}

/// A model's name (`--model`).
/// `--hand-control position|effort`.
pub(crate) fn hand_control(s: &str) -> Result<wipinch_plan::HandControl, String> {
    match s {
        "position" => Ok(wipinch_plan::HandControl::Position),
        "effort" => Ok(wipinch_plan::HandControl::Effort),
        _ => Err(format!("`{s}` is not a hand control; known: position, effort")),
    }
}

pub(crate) fn model(s: &str) -> Result<wipinch_sim::model::Model, String> {
    wipinch_sim::model::Model::from_name(s).ok_or_else(|| {
        let known = wipinch_sim::model::Model::ALL.map(|m| m.name()).join(", ");
        format!("`{s}` is not a model; known: {known}")
    })
}

/// An angle of a bench test (`41.5deg`, `0.72rad`): above 0° and below 90°.
pub(crate) fn angle(s: &str) -> Result<wipinch_mech::units::Deg, String> {
    use wipinch_mech::units::Deg;
    let a: Deg = quantity(s.trim().strip_prefix('+').unwrap_or(s.trim()))
        .map_err(|e| format!("{e}; an angle above 0 and below 90 deg"))?;
    if a.0 < 90.0 {
        Ok(a)
    } else {
        Err(format!("`{s}` = {}° is not allowed: an angle must be above 0 and below 90 deg", a.0))
    }
}

/// A cut piece's area: its sides `10cm*10cm` (or `10cmx10cm`) or the area itself `100cm2`
/// (mm2 | cm2 | m2).
pub(crate) fn cut(s: &str) -> Result<wipinch_mech::measure::Cut, String> {
    use wipinch_mech::measure::Cut;
    use wipinch_mech::units::Cm;
    let t = s.trim();
    if let Some((a, b)) = t.split_once('*').or_else(|| t.split_once('x')) {
        let side = |v: &str| quantity::<Cm>(v).map_err(|e| format!("a side of `{s}`: {e}"));
        return Ok(Cut::Rectangle { length: side(a)?, width: side(b)? });
    }
    let units = [("cm2", 1.0), ("mm2", 1e-2), ("m2", 1e4)];
    let norm = t.replace('²', "2");
    let Some((number, factor)) =
        units.iter().find_map(|(u, f)| norm.strip_suffix(u).map(|n| (n.trim(), *f)))
    else {
        return Err(format!(
            "`{s}` is not an area; write its sides `10cm*10cm` or the area `100cm2` (mm2 | cm2 | m2)"
        ));
    };
    match number.parse::<f64>() {
        // 1 mm² to 100 m²: a piece cut for weighing.
        Ok(v) if (1e-2..=1e6).contains(&(v * factor)) => Ok(Cut::Area { area_cm2: v * factor }),
        Ok(_) => Err(format!("`{s}` must be an area from 1 mm2 to 100 m2")),
        Err(_) => Err(format!("`{s}` is not a number followed by mm2, cm2 or m2")),
    }
}

/// A photo's scale: `90px/cm` (px/mm | px/cm | px/m), in pixels per centimetre, 1 to 1e5.
pub(crate) fn px_per_cm(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let units = [("px/cm", 1.0), ("px/mm", 10.0), ("px/m", 0.01)];
    let Some((n, f)) = units.iter().find_map(|(u, f)| t.strip_suffix(u).map(|n| (n.trim(), *f)))
    else {
        return Err(format!("`{s}` is not a scale; write it as `90px/cm` (px/mm | px/cm | px/m)"));
    };
    match n.parse::<f64>() {
        Ok(v) if (1.0..=1e5).contains(&(v * f)) => Ok(v * f),
        _ => Err(format!("`{s}` must be a scale from 1 to 1e5 px/cm")),
    }
}

/// A pixel position `COLUMN,ROW`, each 0 to 1e5.
pub(crate) fn pixel(s: &str) -> Result<[f64; 2], String> {
    let bad = || format!("`{s}` is not a pixel position; write it as `COLUMN,ROW` (e.g. `60,50`)");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let v = |t: &str| match t.trim().parse::<f64>() {
        Ok(v) if (0.0..=1e5).contains(&v) => Ok(v),
        _ => Err(format!("`{s}`: each of COLUMN,ROW must be a number from 0 to 1e5")),
    };
    Ok([v(x)?, v(y)?])
}
