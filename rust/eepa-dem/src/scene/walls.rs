//! `fix ID all wall/gran model ... primitive type N zplane Z | zcylinder R X Y` (and the x/y
//! variants): the geometry of LIGGGHTS' primitive walls (primitive_wall_definitions.h) and the
//! per-particle contact history a primitive wall keeps (one contact per particle and wall).

use eepa_law::Vec3;

/// A primitive wall's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// The plane x[axis] = position, m.
    Plane { axis: usize, position: f64 },
    /// The cylinder of `radius` (m) along `axis`, through c1 in coordinate (axis+1)%3 and c2 in
    /// coordinate (axis+2)%3, LIGGGHTS' order: `zcylinder R X Y`, `xcylinder R Y Z`, and
    /// `ycylinder R Z X`.
    Cylinder { axis: usize, radius: f64, c1: f64, c2: f64 },
}

impl Primitive {
    /// Parse `STYLE args...` (`zplane Z`, `zcylinder R X Y`, ...). Returns the wall and the
    /// number of words used.
    pub fn parse(args: &[String]) -> Result<(Primitive, usize), String> {
        let style = args.first().ok_or("'primitive type N' needs a wall style (e.g. zplane 0)")?;
        let axis_of = |c: u8| match c {
            b'x' => 0,
            b'y' => 1,
            _ => 2,
        };
        let num = |k: usize, what: &str| -> Result<f64, String> {
            let text = args.get(k).ok_or_else(|| format!("primitive wall {style} needs {what}"))?;
            super::parse::number(text, what)
        };
        match style.as_str() {
            "xplane" | "yplane" | "zplane" => {
                Ok((Primitive::Plane { axis: axis_of(style.as_bytes()[0]), position: num(1, "the plane position")? }, 2))
            }
            "xcylinder" | "ycylinder" | "zcylinder" => {
                let radius = num(1, "the radius")?;
                if !(radius > 0.0) {
                    return Err(format!("primitive wall {style}: radius must be > 0"));
                }
                Ok((
                    Primitive::Cylinder {
                        axis: axis_of(style.as_bytes()[0]),
                        radius,
                        c1: num(2, "the first centre coordinate")?,
                        c2: num(3, "the second centre coordinate")?,
                    },
                    4,
                ))
            }
            other => Err(format!(
                "primitive wall style '{other}' is not supported (xplane, yplane, zplane, xcylinder, ycylinder, zcylinder)"
            )),
        }
    }

    /// LIGGGHTS' `resolveContact`: the gap (distance to the wall minus `radius`, negative when
    /// overlapping) and the vector from the centre to the wall's nearest point.
    #[inline(always)]
    pub fn resolve(&self, pos: Vec3, radius: f64) -> (f64, Vec3) {
        match *self {
            Primitive::Plane { axis, position } => {
                let mut delta = [0.0; 3];
                delta[axis] = position - pos[axis];
                let gap = if pos[axis] > position { pos[axis] - position - radius } else { position - pos[axis] - radius };
                (gap, delta)
            }
            Primitive::Cylinder { axis, radius: wall_radius, c1, c2 } => {
                // Dim<dim>: y = (dim+1)%3, z = (dim+2)%3 (for a z-cylinder: y → x, z → y).
                let a = (axis + 1) % 3;
                let b = (axis + 2) % 3;
                let dy = pos[a] - c1;
                let dz = pos[b] - c2;
                let dist = (dy * dy + dz * dz).sqrt();
                let mut delta = [0.0; 3];
                // compDouble(dist, 0): LIGGGHTS reports a zero gap on the axis.
                if dist < 1e-13 {
                    return (0.0, delta);
                }
                if dist > wall_radius {
                    let fact = (dist - wall_radius) / dist;
                    delta[a] = -dy * fact;
                    delta[b] = -dz * fact;
                    (dist - wall_radius - radius, delta)
                } else {
                    let fact = (wall_radius - dist) / dist;
                    delta[a] = dy * fact;
                    delta[b] = dz * fact;
                    (wall_radius - dist - radius, delta)
                }
            }
        }
    }

    /// Whether a sphere of `radius` at `pos` is within `skin` of touching the wall (the wall's
    /// neighbour list).
    pub fn is_near(&self, pos: Vec3, radius: f64, skin: f64) -> bool {
        self.resolve(pos, radius).0 <= skin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_gap_is_distance_minus_radius_from_either_side() {
        let w = Primitive::Plane { axis: 2, position: 0.0 };
        let (gap, delta) = w.resolve([0.0, 0.0, 4e-4], 5e-4);
        assert!((gap + 1e-4).abs() < 1e-18);
        assert_eq!(delta, [0.0, 0.0, -4e-4]);
        let (gap, _) = w.resolve([0.0, 0.0, -6e-4], 5e-4);
        assert!((gap - 1e-4).abs() < 1e-18);
    }

    #[test]
    fn cylinder_inside_contact_points_outwards() {
        let w = Primitive::Cylinder { axis: 2, radius: 0.0065, c1: 0.0, c2: 0.0 };
        let (gap, delta) = w.resolve([0.006, 0.0, 0.01], 5e-4);
        assert!((gap - 0.0).abs() < 1e-15);
        assert!((delta[0] - 0.0005).abs() < 1e-15 && delta[2] == 0.0);
    }

    #[test]
    fn wall_styles_are_checked() {
        let w: Vec<String> = "zcylinder 0.0065 0 0".split(' ').map(String::from).collect();
        assert_eq!(Primitive::parse(&w).unwrap().1, 4);
        let w: Vec<String> = vec!["sphere".into()];
        assert!(Primitive::parse(&w).unwrap_err().contains("'sphere'"));
    }
}
