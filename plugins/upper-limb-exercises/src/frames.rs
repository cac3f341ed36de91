//! Small 3-D vector work for joint centres and the exercise plane.

use armbench_plugin_api::{PluginError, Table};

use crate::movement::Plane;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3([f64; 3]);

impl Vec3 {
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3([x, y, z])
    }
    pub fn add(&self, o: &Vec3) -> Vec3 {
        Vec3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
    pub fn sub(&self, o: &Vec3) -> Vec3 {
        Vec3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
    pub fn scale(&self, k: f64) -> Vec3 {
        Vec3([self.0[0] * k, self.0[1] * k, self.0[2] * k])
    }
    pub fn dot(&self, o: &Vec3) -> f64 {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    pub fn cross(&self, o: &Vec3) -> Vec3 {
        let (a, b) = (self.0, o.0);
        Vec3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }
    pub fn midpoint(&self, o: &Vec3) -> Vec3 {
        self.lerp(o, 0.5)
    }
    pub fn lerp(&self, o: &Vec3, t: f64) -> Vec3 {
        self.add(&o.sub(self).scale(t))
    }
    pub fn norm(&self) -> f64 {
        self.dot(self).sqrt()
    }
}

/// The plane an angle is measured in: `horizontal` is the direction of positive θ at 90°, `up` the vertical.
pub struct ExercisePlane {
    horizontal: Vec3,
    up: Vec3,
}

impl ExercisePlane {
    /// The absolute angle from the downward vertical of the segment `from → to`, projected on the plane, is
    /// `atan2` of the two sides given here; the caller takes a whole column's arc tangents at once.
    pub fn angle_sides(&self, from: &Vec3, to: &Vec3) -> (f64, f64) {
        let d = to.sub(from);
        (d.dot(&self.horizontal), -d.dot(&self.up))
    }
}

/// Builds the plane from the thorax markers. Where a marker is missing or C7→CLAV is vertical there is no
/// plane: its horizontal axis is NaN, and so is every angle measured in it.
pub fn exercise_plane(c7: Vec3, clav: Vec3, plane: Plane) -> ExercisePlane {
    let up = Vec3::new(0.0, 0.0, 1.0);
    let forward = clav.sub(&c7);
    let horizontal_forward = forward.sub(&up.scale(forward.dot(&up)));
    let n = horizontal_forward.norm();
    // A select, not an early return, so that the loop over a trial's samples stays vector code.
    let inverse = if n.is_finite() && n >= 1e-6 {
        1.0 / n
    } else {
        f64::NAN
    };
    let anterior = horizontal_forward.scale(inverse);
    let horizontal = match plane {
        Plane::Sagittal => anterior,
        Plane::Frontal => anterior.cross(&up),
    };
    ExercisePlane { horizontal, up }
}

/// The x, y, z columns of a marker.
pub fn marker<'t>(table: &'t Table, name: &str) -> Result<[&'t [f64]; 3], PluginError> {
    let axis = |a: &str| {
        table.get(&format!("{name}.{a}")).ok_or_else(|| {
            PluginError(format!(
                "marker `{name}` is missing (need {name}.x, {name}.y, {name}.z)"
            ))
        })
    };
    Ok([axis("x")?, axis("y")?, axis("z")?])
}
