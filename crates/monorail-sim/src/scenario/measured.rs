//! Measured surfaces (`irregularity.<surface>.file`, docs/profiles.md): where a relative path
//! points, which reader reads a file, what may stand beside it, and the profile it gives.

use std::path::Path;
use std::sync::Arc;

use monorail_track::{MeasuredProfile, ProfileError};

use super::fields::FILE;
use super::{Scenario, SurfaceSection};
use crate::error::SimError;

/// Reads a profile file the core does not read itself: NetCDF (`.nc`), which the Python
/// package reads and hands over as columns ([`MeasuredProfile::from_columns`]).
pub type ProfileReader<'a> = &'a mut dyn FnMut(&Path) -> Result<MeasuredProfile, ProfileError>;

/// The reader of a scenario validated from Rust: no NetCDF reader.
pub fn no_netcdf(path: &Path) -> Result<MeasuredProfile, ProfileError> {
    Err(ProfileError::new(
        &path.display().to_string(),
        None,
        "NetCDF profiles are read by the Python package (monorail.Scenario); from Rust give \
         the profile as CSV (docs/profiles.md)",
    ))
}

/// A measured surface of a validated scenario: its profile and the factor on it.
#[derive(Debug, Clone)]
pub struct MeasuredSurface {
    pub profile: Arc<MeasuredProfile>,
    pub scale: f64,
}

/// The field path of a surface's file.
pub(super) fn file_field(surface: &str) -> String {
    FILE.at(surface, 0)
}

impl Scenario {
    /// Every relative `irregularity.<surface>.file` joined to `base` (the scenario file's
    /// directory), so the scenario reads the same files from any working directory.
    pub fn resolve_files(&mut self, base: &Path) {
        let ir = &mut self.irregularity;
        for sf in [&mut ir.running, &mut ir.guide, &mut ir.stabilizing] {
            if let Some(file) = &mut sf.file
                && Path::new(file.as_str()).is_relative()
            {
                *file = base.join(file.as_str()).display().to_string();
            }
        }
    }
}

/// The measured surface `name` of section `sf` with its `file`: the synthesis's fields at
/// their defaults (the file replaces it; only `scale` applies), the file read by its format.
pub(super) fn measured_surface(
    name: &str,
    sf: &SurfaceSection,
    file: &str,
    read_netcdf: ProfileReader,
) -> Result<MeasuredSurface, SimError> {
    let own = SurfaceSection::preset(name);
    let unused = [
        ("psd", sf.psd != own.psd, format!("{:?}", sf.psd)),
        ("table", !sf.table.is_empty(), "a table".into()),
        (
            "independent",
            sf.independent != 0.0,
            sf.independent.to_string(),
        ),
        (
            "wavelength_min",
            sf.wavelength_min != own.wavelength_min,
            sf.wavelength_min.to_string(),
        ),
        (
            "wavelength_max",
            sf.wavelength_max != own.wavelength_max,
            sf.wavelength_max.to_string(),
        ),
        ("unit", sf.unit != own.unit, format!("{:?}", sf.unit)),
        ("two_sided", sf.two_sided, "true".into()),
    ];
    if let Some((key, _, got)) = unused.into_iter().find(|(_, set, _)| *set) {
        return Err(SimError::invalid(
            &format!("irregularity.{name}.{key}"),
            "at its default with file (the measured profile replaces the synthesis; scale \
             multiplies it, each side is given)",
            got,
        ));
    }
    let path = Path::new(file);
    let netcdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("nc"));
    let profile = if netcdf {
        read_netcdf(path)
    } else {
        MeasuredProfile::read_csv(path)
    }
    .map_err(|e| profile_error(name, e))?;
    Ok(MeasuredSurface {
        profile: Arc::new(profile),
        scale: sf.scale,
    })
}

/// A profile's error under its field: `irregularity.running.file: x.csv line 17: ...`.
pub(super) fn profile_error(surface: &str, e: ProfileError) -> SimError {
    SimError::Schema {
        field: file_field(surface),
        reason: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use monorail_track::Surface;

    use super::super::ValidScenario;

    /// A fresh directory for one test's files.
    fn dir(test: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("monorail-{test}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// One car over one span for 1 s at 40 km/h: the grid runs from about -16 m to 13 m.
    const SHORT: &str = "[train]\ncars = 1\n[route]\nn_spans = 1\n[solver]\nt_end = 1.0\n";

    /// A piecewise-linear profile every metre over [-100, 200] m: left `1e-4 (k mod 7)`,
    /// right `-2e-4 (k mod 5)` at station k.
    fn write_profile(path: &std::path::Path, header: &str) {
        let mut text = format!("# a test profile\n{header}\n");
        for k in -100..=200i32 {
            let (l, r) = (
                1e-4 * k.rem_euclid(7) as f64,
                -2e-4 * k.rem_euclid(5) as f64,
            );
            text.push_str(&format!("{k},{l},{r}\n"));
        }
        std::fs::write(path, text).unwrap();
    }

    #[test]
    fn a_file_surface_is_the_files_linear_interpolation_from_the_scenarios_directory() {
        let d = dir("file-surface");
        write_profile(&d.join("guide.csv"), "station_m,left_m,right_m");
        let toml = format!("{SHORT}[irregularity.guide]\nfile = \"guide.csv\"\nscale = 2\n");
        std::fs::write(d.join("s.toml"), &toml).unwrap();
        let v = ValidScenario::from_toml_file(&d.join("s.toml")).unwrap();
        let file = v.scenario().irregularity.guide.file.clone().unwrap();
        assert_eq!(PathBuf::from(file), d.join("guide.csv"));
        assert!(v.surface_specs()[1].is_none() && v.measured_surfaces()[1].is_some());
        let track = v.build().unwrap().track;
        let ir = &track.irregularity;
        // Hand interpolation between the rows, times scale; no taper (station 0.25 is inside
        // the 10 m taper of a synthesized profile). Rounding of the interpolation: 1e-15.
        for s in [-10.75_f64, 0.25, 3.5, 8.3, 11.9] {
            let k = s.floor();
            let f = s - k;
            let row = |k: f64| {
                let k = k as i32;
                (
                    1e-4 * k.rem_euclid(7) as f64,
                    -2e-4 * k.rem_euclid(5) as f64,
                )
            };
            let ((l0, r0), (l1, r1)) = (row(k), row(k + 1.0));
            let (l, dl) = ir.at(Surface::Guide, true, s);
            let (r, _) = ir.at(Surface::Guide, false, s);
            assert!((l - 2.0 * (l0 + f * (l1 - l0))).abs() < 1e-15, "{s}: {l}");
            assert!((r - 2.0 * (r0 + f * (r1 - r0))).abs() < 1e-15, "{s}: {r}");
            assert!((dl - 2.0 * (l1 - l0)).abs() < 1e-12, "{s}: {dl}");
        }
        // The other surfaces are still synthesized.
        assert!(ir.common(Surface::Running).is_some());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn bad_file_surfaces_are_refused_naming_the_field_and_file() {
        let d = dir("bad-file");
        let good = d.join("p.csv");
        write_profile(&good, "station_m,left_m,right_m");
        let short = d.join("short.csv");
        std::fs::write(&short, "station_m,left_m,right_m\n0,0,0\n30,0,0\n").unwrap();
        let err = |extra: &str| {
            ValidScenario::from_toml(&format!("{SHORT}[irregularity.running]\n{extra}\n"))
                .unwrap_err()
                .to_string()
        };
        let file = |p: &PathBuf| format!("file = {:?}", p.display().to_string());
        let e = err(&format!("{}\nindependent = 0.5", file(&good)));
        assert!(
            e.starts_with("irregularity.running.independent: must be at its default with file"),
            "{e}"
        );
        let e = err(&format!("{}\npsd = \"fra6-vertical\"", file(&good)));
        assert!(
            e.starts_with("irregularity.running.psd: must be at its default"),
            "{e}"
        );
        let e = err(&file(&short));
        assert!(
            e.starts_with(&format!(
                "irregularity.running.file: {}: stations 0 to 30 m do not cover -",
                short.display()
            )),
            "{e}"
        );
        let e = err(&file(&d.join("none.csv")));
        assert!(
            e.starts_with(&format!(
                "irregularity.running.file: {}: cannot be read (",
                d.join("none.csv").display()
            )),
            "{e}"
        );
        let e = err(&file(&d.join("p.nc")));
        assert!(
            e.contains(": NetCDF profiles are read by the Python package"),
            "{e}"
        );
        // A disabled surface's file is not read.
        ValidScenario::from_toml(&format!(
            "{SHORT}[irregularity.running]\nenabled = false\n{}\n",
            file(&d.join("none.csv"))
        ))
        .unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn exported_samples_rerun_as_files_give_the_same_track() {
        // The synthesized irregularity (a guide face with independent parts) against the
        // files written from its samples: the same values wherever a tire reads them.
        let d = dir("export");
        let toml = format!("{SHORT}[irregularity.guide]\nindependent = 0.3\n");
        let synthetic = ValidScenario::from_toml(&toml).unwrap();
        let samples = synthetic.irregularity_samples(&mut || false).unwrap();
        let mut files = String::from(SHORT);
        for (surface, s) in Surface::ALL.iter().zip(&samples) {
            let s = s.as_ref().unwrap();
            let path = d.join(format!("{}.csv", surface.name()));
            monorail_track::measured::write_csv(&path, &s.station, [&s.left, &s.right]).unwrap();
            files.push_str(&format!(
                "[irregularity.{}]\nfile = {:?}\n",
                surface.name(),
                path.display().to_string()
            ));
        }
        let measured = ValidScenario::from_toml(&files).unwrap();
        let (a, b) = (synthetic.build().unwrap(), measured.build().unwrap());
        let grid = a.irregularity_grid;
        let mut worst: f64 = 0.0;
        for k in 0..10_000 {
            let s = grid.start + 1.0 + (grid.length - 2.0) * k as f64 / 1e4;
            for surface in Surface::ALL {
                for left in [true, false] {
                    let (x, _) = a.track.irregularity.at(surface, left, s);
                    let (y, _) = b.track.irregularity.at(surface, left, s);
                    worst = worst.max((x - y).abs());
                }
            }
        }
        // Interpolating the weighted sum, not the sum of interpolations: rounding only.
        assert!(worst < 1e-17, "{worst}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
