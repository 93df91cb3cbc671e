//! The CSV recording format (documented in the `taxonomy` module docs), parsed by hand.

use super::{FingerTrack, PointCm, PointTrack, Recording};
use crate::Error;
use crate::units::{Cm, unit_factor};
use std::collections::BTreeMap;

/// What a point column belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Role {
    Tip,
    Obj,
    Floor,
    Pt,
}

impl Role {
    fn prefix(self) -> &'static str {
        match self {
            Role::Tip => "tip",
            Role::Obj => "obj",
            Role::Floor => "floor",
            Role::Pt => "pt",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Column {
    Time,
    Contact(u32),
    /// Role, index, axis (0..3), factor to cm.
    Coord(Role, u32, usize, f64),
}

const ALLOWED: &str = "t_s, tip<i>_<x|y|z>_<mm|cm|m>, obj<i>_…, floor<i>_…, pt<k>_…, contact<i>";

fn index_after(name: &str, prefix: &str) -> Option<u32> {
    let rest = name.strip_prefix(prefix)?;
    if rest.is_empty() || !rest.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    rest.parse().ok()
}

fn column(name: &str) -> Option<Column> {
    if name == "t_s" {
        return Some(Column::Time);
    }
    if let Some(i) = index_after(name, "contact") {
        return Some(Column::Contact(i));
    }
    let mut parts = name.split('_');
    let (head, axis, unit) = (parts.next()?, parts.next()?, parts.next()?);
    if parts.next().is_some() {
        return None;
    }
    let axis = ["x", "y", "z"].iter().position(|&a| a == axis)?;
    let factor = unit_factor::<Cm>(unit)?;
    [Role::Tip, Role::Obj, Role::Floor, Role::Pt].into_iter().find_map(|role| {
        index_after(head, role.prefix()).map(|i| Column::Coord(role, i, axis, factor))
    })
}

/// Parses the CSV recording format.
pub(super) fn parse(text: &str, origin: Option<&str>) -> Result<Recording, Error> {
    let bad = |location: String, problem: String| Error::Recording {
        origin: origin.map(str::to_string),
        location,
        problem,
    };
    let mut lines = text
        .trim_start_matches('\u{feff}')
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (_, header) =
        lines.next().ok_or_else(|| bad("file".into(), "has no header line".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut columns = Vec::with_capacity(names.len());
    for (c, name) in names.iter().enumerate() {
        let col = column(name).ok_or_else(|| {
            bad(
                format!("header, column {}", c + 1),
                format!("`{name}` is not a known column; allowed: {ALLOWED}"),
            )
        })?;
        if names[..c].contains(name) {
            return Err(bad(
                format!("header, column {}", c + 1),
                format!("`{name}` appears twice"),
            ));
        }
        columns.push(col);
    }
    if !columns.contains(&Column::Time) {
        return Err(bad("header".into(), "has no `t_s` column (time in seconds)".into()));
    }

    // Which points exist, and with which axes.
    let mut axes: BTreeMap<(Role, u32), [bool; 3]> = BTreeMap::new();
    for c in &columns {
        if let Column::Coord(role, i, axis, _) = *c {
            axes.entry((role, i)).or_default()[axis] = true;
        }
    }
    let dimension = if axes.values().any(|a| a[2]) { 3 } else { 2 };
    let fingers: Vec<u32> = axes
        .keys()
        .filter(|(r, _)| *r != Role::Pt)
        .map(|&(_, i)| i)
        .chain(columns.iter().filter_map(|c| match c {
            Column::Contact(i) => Some(*i),
            _ => None,
        }))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    if fingers.is_empty() {
        return Err(bad("header".into(), "has no finger columns (tip0_x_mm, obj0_x_mm, …)".into()));
    }
    let unit_of = |role: Role, i: u32| {
        names
            .iter()
            .zip(&columns)
            .find_map(|(n, c)| match c {
                Column::Coord(r, j, _, _) if *r == role && *j == i => n.rsplit('_').next(),
                _ => None,
            })
            .unwrap_or("mm")
    };
    let need = |role: Role, i: u32| -> Result<(), Error> {
        let have = axes.get(&(role, i)).copied().unwrap_or_default();
        for (a, name) in ["x", "y", "z"].iter().enumerate().take(dimension) {
            if !have[a] {
                let why = if dimension == 3 { ", the file has z columns" } else { "" };
                return Err(bad(
                    "header".into(),
                    format!(
                        "has no column `{}{i}_{name}_{}`{why}: every point needs {}",
                        role.prefix(),
                        unit_of(role, i),
                        if dimension == 3 { "x, y and z" } else { "x and y" }
                    ),
                ));
            }
        }
        Ok(())
    };
    for &i in &fingers {
        need(Role::Tip, i)?;
        need(Role::Obj, i)?;
        if axes.contains_key(&(Role::Floor, i)) {
            need(Role::Floor, i)?;
        }
    }
    let extras: Vec<u32> = axes.keys().filter(|(r, _)| *r == Role::Pt).map(|&(_, i)| i).collect();
    for &k in &extras {
        need(Role::Pt, k)?;
    }

    let mut times = Vec::new();
    let mut points: BTreeMap<(Role, u32), Vec<PointCm>> =
        axes.keys().map(|&key| (key, Vec::new())).collect();
    let mut contact: BTreeMap<u32, Vec<bool>> = BTreeMap::new();
    for (line, row) in lines {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(bad(
                format!("line {line}"),
                format!("has {} fields but the header has {}", cells.len(), columns.len()),
            ));
        }
        for track in points.values_mut() {
            track.push([0.0; 3]);
        }
        for (c, (cell, col)) in cells.iter().zip(&columns).enumerate() {
            let at = || format!("line {line}, column `{}`", names[c]);
            match *col {
                Column::Contact(i) => {
                    let v = match *cell {
                        "1" | "true" => true,
                        "0" | "false" => false,
                        _ => {
                            return Err(bad(
                                at(),
                                format!("= `{cell}`; allowed: 1, 0, true, false"),
                            ));
                        }
                    };
                    contact.entry(i).or_default().push(v);
                }
                Column::Time | Column::Coord(..) => {
                    let v: f64 =
                        cell.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
                            bad(at(), format!("= `{cell}` is not a finite number"))
                        })?;
                    if let Column::Coord(role, i, axis, factor) = *col {
                        if let Some(p) = points.get_mut(&(role, i)).and_then(|t| t.last_mut()) {
                            p[axis] = v * factor;
                        }
                    } else {
                        if let Some(&prev) = times.last()
                            && v <= prev
                        {
                            return Err(bad(
                                at(),
                                format!(
                                    "= {v} s is not after the previous row's {prev} s; time must \
                                     increase strictly"
                                ),
                            ));
                        }
                        times.push(v);
                    }
                }
            }
        }
    }
    let mut take = |role: Role, i: u32| points.remove(&(role, i));
    let fingers = fingers
        .iter()
        .map(|&i| FingerTrack {
            name: i.to_string(),
            tip_cm: take(Role::Tip, i).unwrap_or_default(),
            object_cm: take(Role::Obj, i).unwrap_or_default(),
            floor_cm: take(Role::Floor, i),
            in_contact: contact.remove(&i),
        })
        .collect();
    let object_points = extras
        .iter()
        .map(|&k| PointTrack {
            name: format!("pt{k}"),
            track_cm: take(Role::Pt, k).unwrap_or_default(),
        })
        .collect();
    Ok(Recording { times_s: times, dimension, fingers, object_points, phases: None })
}
