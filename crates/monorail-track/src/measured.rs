//! Measured irregularity profiles: the outward displacement of a surface's left and right
//! sides at the stations of a survey, checked once here (whatever file they came from) and
//! resampled onto a run's grid by linear interpolation.
//!
//! The CSV format (docs/profiles.md): `#` lines are comments; the first other line is the
//! header naming the columns `station`, `left` and `right` with their unit, `station_m`,
//! `station [m]` or `station (m)`, or bare when a comment `# units: m` precedes it; every
//! further non-empty line is one row of comma-separated numbers. Only metres are read; other
//! columns are ignored. Other readers (the Python package's NetCDF one) hand their columns to
//! [`MeasuredProfile::from_columns`], so every check is the same.

use std::io::Write;
use std::path::Path;

use thiserror::Error;

use crate::irregularity::MAX_SAMPLES;

/// Largest profile file read (bytes): 1 GiB, some 15 million rows at full precision.
pub const MAX_PROFILE_BYTES: u64 = 1 << 30;

/// The columns a profile needs, in the order a file written here holds them.
pub const COLUMNS: [&str; 3] = ["station", "left", "right"];

/// A profile that cannot be used: the file, where in it (`line 17`, `index 3`), and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}{}: {reason}", .place.as_ref().map(|p| format!(" {p}")).unwrap_or_default())]
pub struct ProfileError {
    pub file: String,
    pub place: Option<String>,
    pub reason: String,
}

impl ProfileError {
    pub fn new(file: &str, place: Option<String>, reason: impl Into<String>) -> Self {
        Self {
            file: file.to_owned(),
            place,
            reason: reason.into(),
        }
    }
}

/// One column as a file holds it: its name, its unit if the file gives one, its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub unit: Option<String>,
    pub values: Vec<f64>,
}

/// A checked measured profile: stations strictly increasing, every value finite, at least two
/// rows, all in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    file: String,
    station: Vec<f64>,
    left: Vec<f64>,
    right: Vec<f64>,
}

impl MeasuredProfile {
    /// The profile of `columns` read from `file`: `station`, `left` and `right` must each be
    /// there once, in metres and of equal length (other columns are ignored); `place(i)`
    /// names row `i` in messages (`line 17`).
    pub fn from_columns(
        file: &str,
        columns: Vec<Column>,
        place: &dyn Fn(usize) -> String,
    ) -> Result<Self, ProfileError> {
        let err = |place: Option<String>, reason: String| ProfileError::new(file, place, reason);
        let mut picked: [Option<Vec<f64>>; 3] = [None, None, None];
        for c in columns {
            let Some(k) = COLUMNS.iter().position(|&n| n == c.name) else {
                continue;
            };
            if picked[k].is_some() {
                return Err(err(None, format!("column {} given twice", c.name)));
            }
            match c.unit.as_deref() {
                Some("m") => {}
                Some(other) => {
                    return Err(err(
                        None,
                        format!(
                            "column {} is in {other:?}; only metres are read (convert it and \
                             name the unit m)",
                            c.name
                        ),
                    ));
                }
                None => {
                    return Err(err(
                        None,
                        format!("column {} has no unit (it must be in metres, m)", c.name),
                    ));
                }
            }
            picked[k] = Some(c.values);
        }
        let [station, left, right] = picked;
        let missing: Vec<&str> = COLUMNS
            .iter()
            .zip([&station, &left, &right])
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| *n)
            .collect();
        let (Some(station), Some(left), Some(right)) = (station, left, right) else {
            return Err(err(
                None,
                format!(
                    "no column {} (a profile has columns station, left, right in m)",
                    missing.join(", ")
                ),
            ));
        };
        let n = station.len();
        if left.len() != n || right.len() != n {
            return Err(err(
                None,
                format!(
                    "columns of unequal length: station {n}, left {}, right {}",
                    left.len(),
                    right.len()
                ),
            ));
        }
        if n < 2 {
            return Err(err(None, format!("{n} rows; a profile needs at least 2")));
        }
        if n > MAX_SAMPLES {
            return Err(err(
                None,
                format!("{n} rows; at most {MAX_SAMPLES} are read"),
            ));
        }
        for i in 0..n {
            for (name, v) in COLUMNS.iter().zip([station[i], left[i], right[i]]) {
                if !v.is_finite() {
                    return Err(err(
                        Some(place(i)),
                        format!("{name} is {v}, not a finite number"),
                    ));
                }
            }
            if i > 0 && station[i] <= station[i - 1] {
                return Err(err(
                    Some(place(i)),
                    format!(
                        "station {} not above the previous {}",
                        station[i],
                        station[i - 1]
                    ),
                ));
            }
        }
        Ok(Self {
            file: file.to_owned(),
            station,
            left,
            right,
        })
    }

    /// Read a CSV profile file (see the module docs) of at most [`MAX_PROFILE_BYTES`].
    pub fn read_csv(path: &Path) -> Result<Self, ProfileError> {
        let file = path.display().to_string();
        let err = |reason: String| ProfileError::new(&file, None, reason);
        let unreadable = |e: std::io::Error| err(format!("cannot be read ({})", io_reason(&e)));
        let meta = std::fs::metadata(path).map_err(unreadable)?;
        if !meta.is_file() {
            return Err(err("not a regular file".into()));
        }
        if meta.len() > MAX_PROFILE_BYTES {
            return Err(err(format!(
                "{} bytes; at most {MAX_PROFILE_BYTES} are read",
                meta.len()
            )));
        }
        let bytes = std::fs::read(path).map_err(unreadable)?;
        let text = String::from_utf8(bytes).map_err(|_| err("not UTF-8 text".into()))?;
        Self::parse_csv(&file, &text)
    }

    /// The profile of CSV `text` read from `file` (see the module docs).
    pub fn parse_csv(file: &str, text: &str) -> Result<Self, ProfileError> {
        let at_line = |line: usize, reason: String| {
            ProfileError::new(file, Some(format!("line {line}")), reason)
        };
        let mut units: Option<String> = None;
        // The header's columns as (name, unit).
        let mut header: Option<Vec<(String, Option<String>)>> = None;
        let mut values: Vec<Vec<f64>> = Vec::new();
        let mut lines: Vec<usize> = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let number = index + 1;
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(comment) = line.strip_prefix('#') {
                if header.is_none()
                    && let Some((key, unit)) = comment.split_once(':')
                    && key.trim().eq_ignore_ascii_case("units")
                {
                    units = Some(unit.trim().to_owned());
                }
                continue;
            }
            let Some(names) = &header else {
                let names: Vec<_> = line.split(',').map(column_name).collect();
                values = vec![Vec::new(); names.len()];
                header = Some(names);
                continue;
            };
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(at_line(
                    number,
                    format!("{} fields, the header has {}", fields.len(), names.len()),
                ));
            }
            for ((field, (name, _)), column) in fields.iter().zip(names).zip(&mut values) {
                if !COLUMNS.contains(&name.as_str()) {
                    continue; // another column: not read
                }
                let v = field.parse::<f64>().map_err(|_| {
                    at_line(
                        number,
                        format!("{name} {:?} is not a number", crate::echo(field)),
                    )
                })?;
                column.push(v);
            }
            lines.push(number);
        }
        let Some(names) = header else {
            return Err(ProfileError::new(
                file,
                None,
                "empty: no header line (station_m,left_m,right_m)",
            ));
        };
        let columns = names
            .into_iter()
            .zip(values)
            .map(|((name, unit), values)| Column {
                name,
                unit: unit.or_else(|| units.clone()),
                values,
            })
            .collect();
        Self::from_columns(file, columns, &|i| format!("line {}", lines[i]))
    }

    /// The file the profile was read from, as messages name it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Stations (m), strictly increasing.
    pub fn station(&self) -> &[f64] {
        &self.station
    }

    /// Outward displacement of the left and right sides (m).
    pub fn sides(&self) -> [&[f64]; 2] {
        [&self.left, &self.right]
    }

    /// `Ok` when the profile's stations cover `[first, last]` (m), the stations a run reads.
    pub fn covers(&self, first: f64, last: f64) -> Result<(), ProfileError> {
        let (lo, hi) = (self.station[0], self.station[self.station.len() - 1]);
        if lo <= first && hi >= last {
            Ok(())
        } else {
            Err(ProfileError::new(
                &self.file,
                None,
                format!(
                    "stations {lo} to {hi} m do not cover {first} to {last} m, the stations \
                     the run reads (docs/profiles.md, Coverage)"
                ),
            ))
        }
    }

    /// Both sides at the `n` stations `start + j dx` by linear interpolation, times `scale`;
    /// at a station of the profile its value exactly, beyond its ends its end value.
    pub fn resample(&self, start: f64, dx: f64, n: usize, scale: f64) -> [Vec<f64>; 2] {
        let s = &self.station;
        let at = |v: &[f64], x: f64| {
            let k = s.partition_point(|&t| t <= x);
            if k == 0 {
                v[0]
            } else if k == s.len() {
                v[k - 1]
            } else {
                let f = (x - s[k - 1]) / (s[k] - s[k - 1]);
                v[k - 1] * (1.0 - f) + v[k] * f
            }
        };
        [&self.left, &self.right].map(|v| {
            (0..n)
                .map(|j| scale * at(v, start + j as f64 * dx))
                .collect()
        })
    }
}

/// Why a file could not be read, without the OS's error number: "No such file or directory".
fn io_reason(e: &std::io::Error) -> String {
    let text = e.to_string();
    match text.rfind(" (os error ") {
        Some(i) => text[..i].to_owned(),
        None => text,
    }
}

/// A header cell as (name, unit): `station_m`, `station [m]`, `station (m)` or `station`
/// (no unit). Only the three profile columns are split at `_`, so other names stay whole.
fn column_name(cell: &str) -> (String, Option<String>) {
    let cell = cell.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some((name, rest)) = cell.split_once(open)
            && let Some(unit) = rest.strip_suffix(close)
        {
            return (name.trim().to_lowercase(), Some(unit.trim().to_owned()));
        }
    }
    if let Some((name, unit)) = cell.rsplit_once('_')
        && COLUMNS.contains(&name.to_lowercase().as_str())
    {
        return (name.to_lowercase(), Some(unit.to_owned()));
    }
    (cell.to_lowercase(), None)
}

/// Write a profile in the CSV format [`MeasuredProfile::read_csv`] reads, every number at
/// full precision (the shortest text that reads back to the same `f64`), so a profile read
/// back is bitwise the one written.
pub fn write_csv(path: &Path, station: &[f64], sides: [&[f64]; 2]) -> std::io::Result<()> {
    let [left, right] = sides;
    if left.len() != station.len() || right.len() != station.len() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "station, left and right must have the same length",
        ));
    }
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        out,
        "# Irregularity profile: outward displacement of the surface's left and right sides \
         (docs/profiles.md)"
    )?;
    writeln!(out, "station_m,left_m,right_m")?;
    for ((s, l), r) in station.iter().zip(left).zip(right) {
        writeln!(out, "{s:?},{l:?},{r:?}")?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<MeasuredProfile, String> {
        MeasuredProfile::parse_csv("p.csv", text).map_err(|e| e.to_string())
    }

    #[test]
    fn a_header_with_units_or_a_units_comment_reads_the_columns_in_any_order() {
        let a = parse("station_m,left_m,right_m\n0,1e-3,-2e-3\n2,3e-3,4e-3\n").unwrap();
        // Other columns, even of text, are not read.
        let b = parse(
            "# survey\n# units: m\n\nright, station ,left,note\n-2e-3,0,1e-3,x\n4e-3,2,3e-3,y\n",
        )
        .unwrap();
        let c = parse("right (m),station [m],left_m,chainage_km\n-2e-3,0,1e-3,5\n4e-3,2,3e-3,6\n")
            .unwrap();
        for p in [&b, &c] {
            assert_eq!(a.station(), p.station());
            assert_eq!(a.sides(), p.sides());
        }
        let e = parse("station_m,left_m,right_m\n0,1e-3,x\n").unwrap_err();
        assert_eq!(e, "p.csv line 2: right \"x\" is not a number");
        assert_eq!(a.sides()[1], &[-2e-3, 4e-3]);
    }

    #[test]
    fn bad_profiles_are_refused_naming_the_file_line_and_reason() {
        let cases = [
            ("", "p.csv: empty: no header line"),
            (
                "station_m,left_m,right_m\n0,0,0\n",
                "p.csv: 1 rows; a profile needs at least 2",
            ),
            (
                "station_m,left_m,right_m\n0,0,0\n1,0,0\n1,0,0\n",
                "p.csv line 4: station 1 not above the previous 1",
            ),
            (
                "station_m,left_m,right_m\n0,0,0\n1,nan,0\n",
                "p.csv line 3: left is NaN, not a finite number",
            ),
            (
                "station_m,left_mm,right_mm\n0,0,0\n1,0,0\n",
                "p.csv: column left is in \"mm\"; only metres are read",
            ),
            (
                "# units: mm\nstation,left,right\n0,0,0\n1,0,0\n",
                "p.csv: column station is in \"mm\"",
            ),
            (
                "station,left,right\n0,0,0\n1,0,0\n",
                "p.csv: column station has no unit",
            ),
            (
                "station_m,left_m\n0,0\n1,0\n",
                "p.csv: no column right (a profile has columns station, left, right in m)",
            ),
            (
                "station_m,left_m,right_m\n0,0,0\n1,0\n",
                "p.csv line 3: 2 fields, the header has 3",
            ),
        ];
        for (text, want) in cases {
            let got = parse(text).unwrap_err();
            assert!(
                got.starts_with(want),
                "{got:?} does not start with {want:?}"
            );
        }
    }

    #[test]
    fn missing_and_unreadable_files_are_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("monorail-measured-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("none.csv");
        let e = MeasuredProfile::read_csv(&missing).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: cannot be read (No such file or directory)",
                missing.display()
            )
        );
        let e = MeasuredProfile::read_csv(&dir).unwrap_err().to_string();
        assert!(e.ends_with(": not a regular file"), "{e}");
        let binary = dir.join("binary.csv");
        std::fs::write(&binary, [0xff, 0xfe, 0x00]).unwrap();
        let e = MeasuredProfile::read_csv(&binary).unwrap_err().to_string();
        assert!(e.ends_with(": not UTF-8 text"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_written_profile_reads_back_bitwise() {
        // Values that need all 17 significant digits, and extremes of the exponent.
        let station: Vec<f64> = (0..50).map(|j| -31.0 + j as f64 * 0.05).collect();
        let left: Vec<f64> = (0..50)
            .map(|j| (j as f64 * 0.7).sin() * 1e-3 / 3.0)
            .collect();
        let mut right: Vec<f64> = left.iter().map(|v| -v * std::f64::consts::PI).collect();
        right[0] = 1e-300;
        right[1] = -0.0;
        let path =
            std::env::temp_dir().join(format!("monorail-written-{}.csv", std::process::id()));
        write_csv(&path, &station, [&left, &right]).unwrap();
        let p = MeasuredProfile::read_csv(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(p.station(), station.as_slice());
        assert_eq!(p.sides(), [left.as_slice(), right.as_slice()]);
    }

    #[test]
    fn resampling_interpolates_linearly_and_covers_its_range() {
        // Two rows: a straight line, so interpolation is exact at every station.
        let p = parse("station_m,left_m,right_m\n-1,0,2\n3,4,-2\n").unwrap();
        let [l, r] = p.resample(-1.0, 0.5, 9, 2.0);
        for (j, (l, r)) in l.iter().zip(&r).enumerate() {
            let s = -1.0 + j as f64 * 0.5;
            assert!((l - 2.0 * (s + 1.0)).abs() < 1e-15, "{j}: {l}");
            assert!((r - 2.0 * (2.0 - (s + 1.0))).abs() < 1e-15, "{j}: {r}");
        }
        // Beyond the last station: its value.
        let [l, _] = p.resample(2.0, 2.0, 2, 1.0);
        assert_eq!(l, vec![3.0, 4.0]);
        assert!(p.covers(-1.0, 3.0).is_ok());
        let e = p.covers(-1.5, 3.0).unwrap_err().to_string();
        assert!(
            e.starts_with("p.csv: stations -1 to 3 m do not cover -1.5 to 3 m"),
            "{e}"
        );
        assert!(p.covers(-1.0, 3.5).is_err());
    }

    #[test]
    fn exported_samples_read_back_give_the_synthesized_irregularity() {
        use crate::irregularity::Psd;
        use crate::surfaces::{Grid, Surface, SurfaceSpec, TrackIrregularity};
        // The reference is the synthesized surfaces' own interpolation of their parts
        // (common signed per side plus the independent part); the measured surface
        // interpolates the exported sums. Linear interpolation commutes with the weighted
        // sum up to rounding: 1e-12 of the profile's 1e-3 m scale.
        let grid = Grid {
            start: -20.0,
            length: 300.0,
            dx: 0.05,
            harmonics: 500,
            taper_start: 0.0,
            taper_length: 10.0,
        };
        let spec = |name: &str, independent| {
            Some(SurfaceSpec {
                psd: Psd::preset(name).unwrap(),
                scale: 1.0,
                independent,
            })
        };
        let synthetic =
            TrackIrregularity::generate(&[spec("running", 0.0), spec("guide", 0.4), None], grid, 9)
                .unwrap();
        let mut measured = TrackIrregularity::none();
        for surface in [Surface::Running, Surface::Guide] {
            let s = synthetic.samples(surface).unwrap();
            assert_eq!(s.station.len(), grid.samples());
            let column = |name: &str, values: &[f64]| Column {
                name: name.into(),
                unit: Some("m".into()),
                values: values.to_vec(),
            };
            let p = MeasuredProfile::from_columns(
                "x",
                vec![
                    column("station", &s.station),
                    column("left", &s.left),
                    column("right", &s.right),
                ],
                &|i| format!("index {i}"),
            )
            .unwrap();
            p.covers(grid.start, grid.start + grid.length).unwrap();
            measured = measured.with_measured(surface, &p, 1.0, grid);
        }
        assert!(synthetic.samples(Surface::Stabilizing).is_none());
        assert!(!measured.has(Surface::Stabilizing));
        let mut worst: f64 = 0.0;
        for k in 0..20_000 {
            let s = grid.start + 0.0137 * k as f64;
            for surface in [Surface::Running, Surface::Guide] {
                for left in [true, false] {
                    let (a, da) = synthetic.at(surface, left, s);
                    let (b, db) = measured.at(surface, left, s);
                    worst = worst.max((a - b).abs()).max((da - db).abs() * grid.dx);
                }
            }
        }
        assert!(worst < 1e-15, "{worst}");
        // The guide's right side is not the left's mirror (independent parts).
        let (l, _) = measured.at(Surface::Guide, true, 50.0);
        let (r, _) = measured.at(Surface::Guide, false, 50.0);
        assert!((l + r).abs() > 1e-6, "{l} {r}");
    }
}
