//! Geometric regions (`region ID block|cylinder ... units box`), used by `create_box` and by
//! insertion fixes.

use eepa_law::Vec3;

use super::parse::{expect_keyword_value, number};

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned box [lo, hi], m.
    Block { lo: Vec3, hi: Vec3 },
    /// Cylinder along `axis` (0 = x, 1 = y, 2 = z) through the point (c1, c2) of the other two
    /// coordinates (in x, y, z order), radius m, from `lo` to `hi` along the axis.
    Cylinder { axis: usize, c1: f64, c2: f64, radius: f64, lo: f64, hi: f64 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub shape: Shape,
    /// `side out`: the region is the outside of the shape.
    pub outside: bool,
}

impl Region {
    /// Parse `region ID STYLE args... [side in|out] [units box]`.
    pub fn parse(args: &[String]) -> Result<Region, String> {
        if args.len() < 2 {
            return Err("expected 'region ID block|cylinder ...'".into());
        }
        let id = args[0].clone();
        let (shape, rest) = match args[1].as_str() {
            "block" => {
                if args.len() < 8 {
                    return Err(format!("region {id} block needs 6 numbers: xlo xhi ylo yhi zlo zhi"));
                }
                let v: Vec<f64> = args[2..8].iter().map(|a| bound(a)).collect::<Result<_, _>>()?;
                (Shape::Block { lo: [v[0], v[2], v[4]], hi: [v[1], v[3], v[5]] }, &args[8..])
            }
            "cylinder" => {
                if args.len() < 8 {
                    return Err(format!("region {id} cylinder needs: dim c1 c2 radius lo hi"));
                }
                let axis = match args[2].as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    other => return Err(format!("region {id} cylinder: axis must be x, y or z, not '{other}'")),
                };
                let c1 = number(&args[3], "c1")?;
                let c2 = number(&args[4], "c2")?;
                let radius = number(&args[5], "radius")?;
                if !(radius > 0.0) {
                    return Err(format!("region {id} cylinder: radius must be > 0"));
                }
                let lo = bound(&args[6])?;
                let hi = bound(&args[7])?;
                (Shape::Cylinder { axis, c1, c2, radius, lo, hi }, &args[8..])
            }
            other => return Err(format!("region style '{other}' is not supported (supported: block, cylinder)")),
        };
        let mut outside = false;
        let mut units_box = false;
        let mut i = 0;
        while i < rest.len() {
            let value = expect_keyword_value(rest, i)?;
            match (rest[i].as_str(), value) {
                ("side", "in") => outside = false,
                ("side", "out") => outside = true,
                ("units", "box") => units_box = true,
                ("units", "lattice") => {
                    return Err("'units lattice' is not supported: no lattice is defined; use 'units box'".into())
                }
                (key, value) => return Err(format!("region keyword '{key} {value}' is not supported")),
            }
            i += 2;
        }
        if !units_box {
            return Err("region needs 'units box' (LIGGGHTS' default 'units lattice' needs a lattice, which is not supported)".into());
        }
        Ok(Region { id, shape, outside })
    }

    /// Whether point `p` is inside the region (boundary included, as LAMMPS).
    pub fn contains(&self, p: Vec3) -> bool {
        let inside = match self.shape {
            Shape::Block { lo, hi } => (0..3).all(|d| p[d] >= lo[d] && p[d] <= hi[d]),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let (a, b) = other_axes(axis);
                let d1 = p[a] - c1;
                let d2 = p[b] - c2;
                // region_cylinder.cpp compares the distance, not its square.
                (d1 * d1 + d2 * d2).sqrt() <= radius && p[axis] >= lo && p[axis] <= hi
            }
        };
        inside != self.outside
    }

    /// LIGGGHTS' `match_cut` for a `side in` region: whether a point inside lies closer than
    /// `cut` to the surface (`surface_interior` finds a contact). Points outside do not.
    pub fn near_surface_inside(&self, p: Vec3, cut: f64) -> bool {
        if self.outside {
            return false;
        }
        match self.shape {
            Shape::Block { lo, hi } => {
                if !(0..3).all(|d| p[d] >= lo[d] && p[d] <= hi[d]) {
                    return false;
                }
                (0..3).any(|d| p[d] - lo[d] < cut || hi[d] - p[d] < cut)
            }
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let (a, b) = other_axes(axis);
                let (d1, d2) = (p[a] - c1, p[b] - c2);
                let r = (d1 * d1 + d2 * d2).sqrt();
                if r > radius || p[axis] < lo || p[axis] > hi {
                    return false;
                }
                (radius - r < cut && r > 0.0) || p[axis] - lo < cut || hi - p[axis] < cut
            }
        }
    }

    /// Axis-aligned bounds of the shape (`None` for `side out`).
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        if self.outside {
            return None;
        }
        Some(match self.shape {
            Shape::Block { lo, hi } => (lo, hi),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let (a, b) = other_axes(axis);
                let mut l = [0.0; 3];
                let mut h = [0.0; 3];
                l[axis] = lo;
                h[axis] = hi;
                l[a] = c1 - radius;
                h[a] = c1 + radius;
                l[b] = c2 - radius;
                h[b] = c2 + radius;
                (l, h)
            }
        })
    }
}

/// The two coordinates other than `axis`, in x, y, z order.
pub fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

fn bound(text: &str) -> Result<f64, String> {
    match text {
        "INF" | "EDGE" => Err(format!("region bound '{text}' is not supported; give a number")),
        _ => number(text, "region bound"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn block_contains_its_boundary() {
        let r = Region::parse(&words("box block -1 1 -1 1 0 2 units box")).unwrap();
        assert!(r.contains([1.0, -1.0, 0.0]));
        assert!(!r.contains([1.1, 0.0, 0.0]));
    }

    #[test]
    fn cylinder_along_z() {
        let r = Region::parse(&words("c cylinder z 0 0 1 0 5 units box")).unwrap();
        assert!(r.contains([0.7, 0.7, 1.0]));
        assert!(!r.contains([0.8, 0.8, 1.0]));
        assert_eq!(r.bounds().unwrap(), ([-1.0, -1.0, 0.0], [1.0, 1.0, 5.0]));
    }

    #[test]
    fn lattice_units_are_refused() {
        let e = Region::parse(&words("box block 0 1 0 1 0 1")).unwrap_err();
        assert!(e.contains("units box"), "{e}");
    }
}
