//! Triangle meshes of `fix ID all mesh/surface[/stress] file F.stl type N [scale s]
//! [move x y z] [reference_point x y z]` (ASCII STL), with LIGGGHTS' geometry:
//!
//! - per-triangle edge vectors, lengths, normal, edge normals and obtuse corner as
//!   surface_mesh_I.h computes them from the nodes after the load-time `move` and `scale`
//!   (dividing as LIGGGHTS does, by multiplying with the inverse);
//! - mesh topology: an edge shared by two triangles is active on one of them only (the higher
//!   ID), or on neither when they are coplanar; a corner is active on one triangle only (the
//!   highest ID around it), and on none when two of its edges are colinear or none is active;
//! - the sphere–triangle contact of tri_mesh_I.h (`resolveTriSphereContactBary`): face, edge or
//!   corner by barycentric sign, with inactive edges and corners skipped, so a sphere touching
//!   a shared edge or corner gets one contact;
//! - the global force/torque of `mesh/surface/stress` (mesh_module_stress.cpp): force 1–3,
//!   torque 4–6 about the reference point, reference point 7–9, which moves with the mesh.

use eepa_law::Vec3;

use eepa_law::vector::remove_normal;

use crate::scene::random::RanPark;

/// The seed of every mesh's random stream (multi_node_mesh_I.h).
const MESH_SEED: i32 = 179424799;

/// LIGGGHTS' SMALL_TRIMESH.
const SMALL: f64 = 1e-10;
/// LIGGGHTS' LARGE_TRIMESH: the gap reported for a contact on an inactive edge or corner.
pub const LARGE: f64 = 1e6;
/// Default node-matching precision (EPSILON_PRECISION), m.
pub const DEFAULT_PRECISION: f64 = 1e-8;
/// Default coplanarity threshold: |n1·n2| ≥ 1 − 1e-5.
const CURVATURE: f64 = 1.0 - 1e-5;

#[inline(always)]
fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline(always)]
fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline(always)]
fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
#[inline(always)]
fn mag(a: Vec3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
#[inline(always)]
/// LIGGGHTS' vectorScalarDiv3D: a multiplication by 1/s, which rounds differently from a
/// division (a unit normal can come out 1 − 2⁻⁵³ long).
fn div(a: Vec3, s: f64) -> Vec3 {
    let inv = 1.0 / s;
    [inv * a[0], inv * a[1], inv * a[2]]
}

/// One triangle and the quantities LIGGGHTS keeps for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    /// Nodes, m.
    pub node: [Vec3; 3],
    /// Mean of the nodes, m.
    pub center: Vec3,
    /// Unit vector from node k to node k+1.
    pub edge_vec: [Vec3; 3],
    /// Length of edge k, m.
    pub edge_len: [f64; 3],
    /// Unit normal, edge_vec[0] × edge_vec[1].
    pub normal: Vec3,
    /// Unit in-plane normal of edge k (edge_vec × normal), outwards.
    pub edge_norm: [Vec3; 3],
    /// Corner with an obtuse angle, if any.
    pub obtuse: Option<usize>,
    /// Bounding radius about the center, m.
    pub r_bound: f64,
    pub edge_active: [bool; 3],
    pub corner_active: [bool; 3],
    /// Triangles sharing an edge with this one (indices), in the order found.
    pub neighbours: Vec<usize>,
    /// STL line where the facet starts.
    pub line: usize,
}

impl Triangle {
    fn new(node: [Vec3; 3], line: usize) -> Triangle {
        let mut center = [0.0; 3];
        for n in &node {
            center = [n[0] + center[0], n[1] + center[1], n[2] + center[2]];
        }
        let center = div(center, 3.0);
        let r_bound = node.iter().map(|n| mag(sub(center, *n))).fold(0.0, f64::max);
        let mut edge_vec = [[0.0; 3]; 3];
        let mut edge_len = [0.0; 3];
        for i in 0..3 {
            let v = sub(node[(i + 1) % 3], node[i]);
            edge_len[i] = mag(v);
            edge_vec[i] = div(v, edge_len[i]);
        }
        let mut normal = cross(edge_vec[0], edge_vec[1]);
        if mag(normal) < 1e-15 {
            normal = cross(edge_vec[1], edge_vec[2]);
        }
        let normal = div(normal, mag(normal));
        let mut edge_norm = [[0.0; 3]; 3];
        for i in 0..3 {
            let e = cross(edge_vec[i], normal);
            edge_norm[i] = if mag(e) < 1e-15 { edge_vec[(i + 1) % 3] } else { div(e, mag(e)) };
        }
        let mut obtuse = None;
        for i in 0..3 {
            if dot(edge_vec[i], edge_vec[(i + 2) % 3]) > 0.0 {
                obtuse = Some(i);
            }
        }
        Triangle {
            node,
            center,
            edge_vec,
            edge_len,
            normal,
            edge_norm,
            obtuse,
            r_bound,
            edge_active: [true; 3],
            corner_active: [true; 3],
            neighbours: Vec::new(),
            line,
        }
    }

    fn recompute_bounds(&mut self) {
        let mut center = [0.0; 3];
        for n in &self.node {
            center = [n[0] + center[0], n[1] + center[1], n[2] + center[2]];
        }
        self.center = div(center, 3.0);
        self.r_bound = self.node.iter().map(|n| mag(sub(self.center, *n))).fold(0.0, f64::max);
    }

    /// Area, m² (LIGGGHTS' calcArea).
    pub fn area(&self) -> f64 {
        0.5 * mag(cross(self.edge_vec[0], self.edge_vec[1])) * self.edge_len[0] * self.edge_len[1]
    }
}

/// Where a sphere touches a triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriContact {
    /// Distance to the nearest point minus the sphere radius, m (≤ 0: overlapping);
    /// [`LARGE`] for a contact on an inactive edge or corner.
    pub gap: f64,
    /// From the sphere's centre to the nearest point, m.
    pub delta: Vec3,
    /// Barycentric coordinates of the nearest point.
    pub bary: [f64; 3],
    /// LIGGGHTS' barySign: 7 for a face contact.
    pub bary_sign: u8,
}

/// A mesh and its `mesh/surface/stress` accumulators.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// ID of the fix that owns it.
    pub fix_id: String,
    /// `type N`: the atom type its material is read at.
    pub wall_type: u32,
    pub tris: Vec<Triangle>,
    /// Node-matching precision, m.
    pub precision: f64,
    /// A `move/mesh` moves this mesh (its nodes are checked for neighbour rebuilds).
    pub moving: bool,
    /// Velocity of every node this step, m/s (a linear `move/mesh`); `None` while at rest —
    /// also during a run's set-up, where LIGGGHTS' fix move/mesh zeroes the node velocities.
    pub velocity: Option<Vec3>,
    /// Nodes at the last neighbour build, to trigger the next.
    pub nodes_at_build: Vec<[Vec3; 3]>,
    /// `mesh/surface/stress`: track force and torque.
    pub stress: bool,
    /// Reference point of the torque, m; moves with the mesh.
    pub reference_point: Vec3,
    /// Sum of the forces particles exert on the mesh this step, N.
    pub force: Vec3,
    /// Their torque about the reference point, N m.
    pub torque: Vec3,
    force_old: Vec3,
    torque_old: Vec3,
    /// `force`/`torque` are complete for this step (after final_integrate).
    updated: bool,
    /// `mesh/surface/stress`: each triangle's force this step, N, and its normal and shear
    /// stress at the end of the step, Pa (MeshModuleStress::calc_total_force).
    pub tri_force: Vec<Vec3>,
    pub sigma_n: Vec<f64>,
    pub sigma_t: Vec<f64>,
    /// `wear finnie`: the wear model's state.
    pub wear: Option<Wear>,
    /// Node velocities of a rotating mesh (`move/mesh rotate`), per triangle and node, m/s;
    /// `None` while at rest or moving with one velocity.
    pub node_velocity: Option<Vec<[Vec3; 3]>>,
    /// The triangles' areas accumulated in triangle order (SurfaceMesh's areaAcc), m²: kept
    /// with the edge lengths they come from.
    area_acc: Vec<f64>,
    /// `surface_vel`: each triangle's node velocity, m/s (the nodes do not move).
    pub surface_velocity: Option<Vec<Vec3>>,
    /// The mesh's own random stream (MultiNodeMesh::random_, seeded 179424799 for every
    /// mesh), from which an insertion face draws its random points.
    pub random: RanPark,
    /// The cosine below which two faces or edges count as not parallel (SurfaceMesh's
    /// curvature_: 1 − 1e-5, or cos of the `curvature` option's angle).
    pub curvature: f64,
    /// `curvature_tolerant yes`: a corner sharper than the curvature is a warning, not an error.
    pub curvature_tolerant: bool,
    /// The first run's set-up has checked the corners (SurfaceMesh::qualityCheck runs once).
    pub checked: bool,
}

impl Mesh {
    /// Read an ASCII STL file.
    pub fn read_stl(path: &str, fix_id: &str, wall_type: u32) -> Result<Mesh, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read STL file '{path}': {e}"))?;
        if !text.trim_start().starts_with("solid") {
            return Err(format!("STL file '{path}' is not ASCII STL (binary STL is not supported)"));
        }
        let mut tris = Vec::new();
        let mut vertices: Vec<Vec3> = Vec::new();
        let mut facet_line = 0;
        let mut in_facet = false;
        for (k, line) in text.lines().enumerate() {
            let words: Vec<&str> = line.split_whitespace().collect();
            let lineno = k + 1;
            match words.first().copied() {
                Some("facet") => {
                    if in_facet {
                        return Err(format!("{path}:{lineno}: new facet begins without closing the prior one"));
                    }
                    in_facet = true;
                    facet_line = lineno;
                    vertices.clear();
                }
                Some("vertex") => {
                    if words.len() < 4 || !in_facet {
                        return Err(format!("{path}:{lineno}: malformed vertex"));
                    }
                    let mut v = [0.0; 3];
                    for d in 0..3 {
                        v[d] = words[1 + d].parse::<f64>().map_err(|_| format!("{path}:{lineno}: bad number '{}'", words[1 + d]))?;
                    }
                    vertices.push(v);
                }
                Some("endfacet") => {
                    if vertices.len() != 3 {
                        return Err(format!("{path}:{lineno}: facet has {} vertices (only triangles are supported)", vertices.len()));
                    }
                    in_facet = false;
                    tris.push(Triangle::new([vertices[0], vertices[1], vertices[2]], facet_line));
                }
                _ => {}
            }
        }
        if tris.is_empty() {
            return Err(format!("STL file '{path}' has no facets"));
        }
        let mut mesh = Mesh {
            fix_id: fix_id.to_string(),
            wall_type,
            tris,
            precision: DEFAULT_PRECISION,
            moving: false,
            velocity: None,
            nodes_at_build: Vec::new(),
            stress: false,
            reference_point: [0.0; 3],
            force: [0.0; 3],
            torque: [0.0; 3],
            force_old: [0.0; 3],
            torque_old: [0.0; 3],
            updated: false,
            tri_force: Vec::new(),
            sigma_n: Vec::new(),
            sigma_t: Vec::new(),
            wear: None,
            area_acc: Vec::new(),
            surface_velocity: None,
            node_velocity: None,
            random: RanPark::new(MESH_SEED),
            curvature: CURVATURE,
            curvature_tolerant: false,
            checked: false,
        };
        mesh.accumulate_areas();
        Ok(mesh)
    }

    /// SurfaceMesh's areaAcc from the triangles' current edges.
    fn accumulate_areas(&mut self) {
        let mut sum = 0.0;
        self.area_acc = self
            .tris
            .iter()
            .map(|t| {
                sum += t.area();
                sum
            })
            .collect();
    }

    /// `move dx dy dz` at load time, or one step of `move/mesh linear`.
    pub fn translate(&mut self, d: Vec3) {
        for t in &mut self.tris {
            for n in &mut t.node {
                *n = [n[0] + d[0], n[1] + d[1], n[2] + d[2]];
            }
            t.center = [t.center[0] + d[0], t.center[1] + d[1], t.center[2] + d[2]];
        }
    }

    /// MultiNodeMesh::move(total): every node at its position in `orig` plus `total`, the
    /// centres again from the nodes (the servo wall's move).
    pub fn place(&mut self, orig: &[[Vec3; 3]], total: Vec3) {
        for (t, o) in self.tris.iter_mut().zip(orig) {
            let mut center = [0.0; 3];
            for (n, o) in t.node.iter_mut().zip(o) {
                *n = [o[0] + total[0], o[1] + total[1], o[2] + total[2]];
                center = [n[0] + center[0], n[1] + center[1], n[2] + center[2]];
            }
            t.center = div(center, 3.0);
        }
    }

    /// Load-time translation (LIGGGHTS recomputes the centres from the nodes).
    pub fn translate_at_load(&mut self, d: Vec3) {
        for t in &mut self.tris {
            for n in &mut t.node {
                *n = [n[0] + d[0], n[1] + d[1], n[2] + d[2]];
            }
            t.recompute_bounds();
        }
    }

    /// `rotate axis X Y Z angle A` at load time (FixMesh::rotateMesh): about the axis through
    /// the origin by A degrees, with LIGGGHTS' π (3.14159265) and its quaternion products.
    pub fn rotate_at_load(&mut self, axis: Vec3, degrees: f64) {
        self.rotate_nodes(rotation(axis, degrees * 3.14159265 / 180.0), [0.0; 3]);
    }

    /// MultiNodeMesh::rotate(dQ, origin): every node about `origin` by the unit quaternion
    /// `q`, the centres again from the nodes (the bounding radii are a rotation's invariant).
    pub fn rotate_nodes(&mut self, q: [f64; 4], origin: Vec3) {
        let shift = dot(origin, origin) > 0.0;
        for t in &mut self.tris {
            let mut center = [0.0; 3];
            for n in &mut t.node {
                let p = if shift { sub(*n, origin) } else { *n };
                let r = quat_rotate(q, p);
                *n = if shift { [r[0] + origin[0], r[1] + origin[1], r[2] + origin[2]] } else { r };
                center = [n[0] + center[0], n[1] + center[1], n[2] + center[2]];
            }
            t.center = div(center, 3.0);
        }
    }

    /// Turn the stored edge vectors, edge normals and normals with `q` (TrackingMesh::rotate:
    /// they are properties of frame 'scale_trans_invariant'; a rebuild recomputes them from
    /// the nodes, [`Mesh::refresh_surface`]).
    pub fn rotate_properties(&mut self, q: [f64; 4]) {
        for t in &mut self.tris {
            for k in 0..3 {
                t.edge_vec[k] = quat_rotate(q, t.edge_vec[k]);
                t.edge_norm[k] = quat_rotate(q, t.edge_norm[k]);
            }
            t.normal = quat_rotate(q, t.normal);
        }
    }

    /// The square of the largest node speed this step, m²/s².
    pub fn max_node_speed_sq(&self) -> f64 {
        let sq = |v: &Vec3| dot(*v, *v);
        match (&self.node_velocity, self.velocity) {
            (Some(nv), _) => nv.iter().flatten().map(sq).fold(0.0, f64::max),
            (None, Some(v)) => sq(&v),
            (None, None) => 0.0,
        }
    }

    /// `scale s` at load time.
    pub fn scale(&mut self, s: f64) {
        for t in &mut self.tris {
            for n in &mut t.node {
                *n = [n[0] * s, n[1] * s, n[2] * s];
            }
            for l in &mut t.edge_len {
                *l *= s;
            }
            t.recompute_bounds();
        }
        self.accumulate_areas();
    }

    /// Edge vectors and lengths, normals, edge normals and obtuse corners again from the
    /// nodes, after the load-time `move`/`scale` (LIGGGHTS' initial set-up recalculates them,
    /// SurfaceMesh::recalcLocalSurfProperties; the centres keep what the operations made).
    pub fn refresh_surface(&mut self) {
        for t in &mut self.tris {
            let fresh = Triangle::new(t.node, t.line);
            t.edge_vec = fresh.edge_vec;
            t.edge_len = fresh.edge_len;
            t.normal = fresh.normal;
            t.edge_norm = fresh.edge_norm;
            t.obtuse = fresh.obtuse;
        }
        self.accumulate_areas();
    }

    fn nodes_equal(&self, a: Vec3, b: Vec3) -> bool {
        (0..3).all(|d| comp_double(a[d], b[d], self.precision))
    }

    fn contains_node(&self, t: usize, p: Vec3) -> Option<usize> {
        (0..3).find(|&k| self.nodes_equal(self.tris[t].node[k], p))
    }

    fn coplanar(&self, a: usize, b: usize) -> bool {
        dot(self.tris[a].normal, self.tris[b].normal).abs() >= self.curvature
    }

    /// Build the topology: neighbours, active edges and corners (surface_mesh_I.h).
    pub fn build_topology(&mut self) {
        let n = self.tris.len();
        for t in &mut self.tris {
            t.edge_active = [true; 3];
            t.corner_active = [true; 3];
            t.neighbours.clear();
        }
        for i in 0..n {
            for j in 0..i {
                let dc = sub(self.tris[i].center, self.tris[j].center);
                let reach = self.tris[i].r_bound + self.tris[j].r_bound;
                if dot(dc, dc) > reach * reach * (1.0 + 1e-12) + self.precision {
                    continue;
                }
                if let Some((ie, je)) = self.shared_edge(i, j) {
                    self.tris[i].neighbours.push(j);
                    self.tris[j].neighbours.push(i);
                    let coplanar = self.coplanar(i, j);
                    if !coplanar || self.coplanar_overlap(i, ie, j, je) {
                        // The lower ID loses the edge (i > j here).
                        self.tris[i].edge_active[ie] = true;
                        self.tris[j].edge_active[je] = false;
                    } else {
                        self.tris[i].edge_active[ie] = false;
                        self.tris[j].edge_active[je] = false;
                    }
                }
            }
        }
        for i in 0..n {
            for k in 0..3 {
                self.handle_corner(i, k);
            }
        }
    }

    /// The edges (of i, of j) two triangles share, if they share two nodes.
    fn shared_edge(&self, i: usize, j: usize) -> Option<(usize, usize)> {
        let mut found: Vec<(usize, usize)> = Vec::new();
        for a in 0..3 {
            for b in 0..3 {
                if self.nodes_equal(self.tris[i].node[a], self.tris[j].node[b]) {
                    found.push((a, b));
                }
            }
        }
        if found.len() < 2 {
            return None;
        }
        let (i1, j1) = found[0];
        let (i2, j2) = found[1];
        let edge = |n1: usize, n2: usize| if n1 + n2 == 2 { 2 } else { n1.min(n2) };
        Some((edge(i1, i2), edge(j1, j2)))
    }

    fn coplanar_overlap(&self, i: usize, ie: usize, j: usize, je: usize) -> bool {
        let p_ref = self.tris[i].node[ie];
        let n = self.tris[i].edge_norm[ie];
        let vi = sub(self.tris[i].node[(ie + 2) % 3], p_ref);
        let vj = sub(self.tris[j].node[(je + 2) % 3], p_ref);
        dot(vi, n) * dot(vj, n) > 0.0
    }

    fn handle_corner(&mut self, t: usize, k: usize) {
        let node = self.tris[t].node[k];
        let mut visited = Vec::new();
        let mut has_node = Vec::new();
        let mut edges: Vec<Vec3> = Vec::new();
        let mut ends: Vec<Vec3> = Vec::new();
        let mut any_active = false;
        self.check_node(t, node, &mut visited, &mut has_node, &mut edges, &mut ends, &mut any_active);
        let max_id = has_node.iter().copied().max().unwrap_or(t);
        let mut colinear = false;
        for a in 0..edges.len() {
            for b in a + 1..edges.len() {
                if dot(edges[a], edges[b]).abs() > self.curvature && !self.nodes_equal(ends[a], ends[b]) {
                    colinear = true;
                }
            }
        }
        self.tris[t].corner_active[k] = !colinear && any_active && t == max_id;
    }

    #[allow(clippy::too_many_arguments)]
    fn check_node(
        &self,
        t: usize,
        node: Vec3,
        visited: &mut Vec<usize>,
        has_node: &mut Vec<usize>,
        edges: &mut Vec<Vec3>,
        ends: &mut Vec<Vec3>,
        any_active: &mut bool,
    ) {
        if visited.contains(&t) {
            return;
        }
        visited.push(t);
        let Some(k) = self.contains_node(t, node) else { return };
        let tri = &self.tris[t];
        has_node.push(t);
        edges.push(tri.edge_vec[k]);
        edges.push(tri.edge_vec[(k + 2) % 3]);
        ends.push(tri.node[(k + 1) % 3]);
        ends.push(tri.node[(k + 2) % 3]);
        if tri.edge_active[k] || tri.edge_active[(k + 2) % 3] {
            *any_active = true;
        }
        for &nb in &tri.neighbours {
            self.check_node(nb, node, visited, has_node, edges, ends, any_active);
        }
    }

    /// Whether triangles a and b are coplanar and neighbours or share a node
    /// (`areCoplanarNodeNeighs`).
    pub fn coplanar_node_neighbours(&self, a: usize, b: usize) -> bool {
        let neighbours = self.tris[a].neighbours.contains(&b);
        let shares_node = !neighbours && self.tris[b].node.iter().any(|&n| self.contains_node(a, n).is_some());
        if !neighbours && !shares_node {
            return false;
        }
        dot(self.tris[a].normal, self.tris[b].normal).abs() > self.curvature
    }

    /// LIGGGHTS' `resolveTriSphereNeighbuild`: whether a sphere may touch triangle `t` before
    /// the next rebuild.
    pub fn is_near(&self, t: usize, centre: Vec3, radius: f64, skin: f64) -> bool {
        let tri = &self.tris[t];
        let max_dist = radius + skin;
        if dot(tri.normal, sub(centre, tri.center)).abs() > max_dist {
            return false;
        }
        for k in 0..3 {
            let d = dot(tri.edge_norm[k], sub(centre, tri.node[k]));
            if d > 0.0 && d * d > max_dist * max_dist {
                return false;
            }
        }
        true
    }

    /// Whether a sphere may touch triangle `t` now: not if its centre lies outside the
    /// triangle's bounding sphere or farther from its plane than its radius. Both bounds are
    /// widened by 1e-6 of themselves, far beyond the round-off between a moved mesh's centres
    /// and nodes, so that a sphere this rejects is one [`Self::resolve`] finds apart too: the
    /// cheap test spares the full one for the many candidates a long skin lists.
    #[inline]
    pub fn may_touch(&self, t: usize, centre: Vec3, radius: f64) -> bool {
        const WIDEN: f64 = 1.0 + 1e-6;
        let tri = &self.tris[t];
        let d = sub(centre, tri.center);
        let reach = (tri.r_bound + radius) * WIDEN;
        dot(d, d) <= reach * reach && dot(tri.normal, d).abs() <= radius * WIDEN
    }

    /// Nearest point of triangle `t` to a sphere (`resolveTriSphereContactBary`, skipping
    /// inactive edges and corners).
    pub fn resolve(&self, t: usize, centre: Vec3, radius: f64) -> TriContact {
        let tri = &self.tris[t];
        let to_centre = sub(centre, tri.node[0]);
        // calcBaryTriCoords
        let a = dot(to_centre, tri.edge_vec[0]);
        let b = dot(to_centre, tri.edge_vec[2]);
        let c = dot(tri.edge_vec[0], tri.edge_vec[2]);
        let one_min_c_sqr = 1.0 - c * c;
        let mut bary = [0.0; 3];
        bary[1] = (a - b * c) / (tri.edge_len[0] * one_min_c_sqr);
        bary[2] = (a * c - b) / (tri.edge_len[2] * one_min_c_sqr);
        bary[0] = 1.0 - bary[1] - bary[2];
        let invlen = 1.0 / (2.0 * tri.r_bound);
        let limit = -self.precision * invlen;
        let sign = (bary[0] > limit) as u8 + 2 * (bary[1] > limit) as u8 + 4 * (bary[2] > limit) as u8;
        let mut delta = [0.0; 3];
        let d = match sign {
            1 => self.corner(t, 0, centre, &mut delta, &mut bary),
            2 => self.corner(t, 1, centre, &mut delta, &mut bary),
            3 => self.edge(t, 0, centre, &mut delta, &mut bary),
            4 => self.corner(t, 2, centre, &mut delta, &mut bary),
            5 => self.edge(t, 2, centre, &mut delta, &mut bary),
            6 => self.edge(t, 1, centre, &mut delta, &mut bary),
            7 => {
                let d_norm = dot(tri.normal, to_centre);
                let on_plane = sub(centre, [tri.normal[0] * d_norm, tri.normal[1] * d_norm, tri.normal[2] * d_norm]);
                dist(centre, on_plane, &mut delta)
            }
            // All three coordinates ≤ −precision cannot happen for a real triangle.
            _ => LARGE,
        };
        TriContact { gap: d - radius, delta, bary, bary_sign: sign }
    }

    fn edge(&self, t: usize, e: usize, p: Vec3, delta: &mut Vec3, bary: &mut [f64; 3]) -> f64 {
        let tri = &self.tris[t];
        let (ip, ipp) = ((e + 1) % 3, (e + 2) % 3);
        let along = dot(sub(p, tri.node[e]), tri.edge_vec[e]);
        if along < -SMALL {
            if !tri.corner_active[e] {
                return LARGE;
            }
            *bary = [0.0; 3];
            bary[e] = 1.0;
            dist(p, tri.node[e], delta)
        } else if along > tri.edge_len[e] + SMALL {
            if !tri.corner_active[ip] {
                return LARGE;
            }
            *bary = [0.0; 3];
            bary[ip] = 1.0;
            dist(p, tri.node[ip], delta)
        } else {
            if !tri.edge_active[e] {
                return LARGE;
            }
            let n = tri.node[e];
            let v = tri.edge_vec[e];
            let closest = [n[0] + along * v[0], n[1] + along * v[1], n[2] + along * v[2]];
            bary[ipp] = 0.0;
            bary[e] = 1.0 - along / tri.edge_len[e];
            bary[ip] = 1.0 - bary[e];
            dist(p, closest, delta)
        }
    }

    fn corner(&self, t: usize, k: usize, p: Vec3, delta: &mut Vec3, bary: &mut [f64; 3]) -> f64 {
        let tri = &self.tris[t];
        let (ip, ipp) = ((k + 1) % 3, (k + 2) % 3);
        let n = tri.node[k];
        if tri.obtuse == Some(k) {
            let to_p = sub(p, n);
            let along = dot(to_p, tri.edge_vec[ipp]);
            if along < SMALL {
                if along > -tri.edge_len[ipp] {
                    if !tri.edge_active[ipp] {
                        return LARGE;
                    }
                    let v = tri.edge_vec[ipp];
                    let closest = [n[0] + along * v[0], n[1] + along * v[1], n[2] + along * v[2]];
                    bary[ip] = 0.0;
                    bary[k] = 1.0 + along / tri.edge_len[ipp];
                    bary[ipp] = 1.0 - bary[k];
                    return dist(p, closest, delta);
                }
                if !tri.corner_active[ipp] {
                    return LARGE;
                }
                *bary = [0.0; 3];
                bary[ipp] = 1.0;
                return dist(p, tri.node[ipp], delta);
            }
            let along = dot(to_p, tri.edge_vec[k]);
            if along > -SMALL {
                if along < tri.edge_len[k] {
                    if !tri.edge_active[k] {
                        return LARGE;
                    }
                    let v = tri.edge_vec[k];
                    let closest = [n[0] + along * v[0], n[1] + along * v[1], n[2] + along * v[2]];
                    bary[ipp] = 0.0;
                    bary[k] = 1.0 - along / tri.edge_len[k];
                    bary[ip] = 1.0 - bary[k];
                    return dist(p, closest, delta);
                }
                if !tri.corner_active[ip] {
                    return LARGE;
                }
                *bary = [0.0; 3];
                bary[ip] = 1.0;
                return dist(p, tri.node[ip], delta);
            }
        }
        if !tri.corner_active[k] {
            return LARGE;
        }
        *bary = [0.0; 3];
        bary[k] = 1.0;
        dist(p, tri.node[k], delta)
    }

    /// Velocity of the mesh at a point of triangle `t` with barycentric coordinates `bary`,
    /// m/s, as LIGGGHTS interpolates the node velocities.
    pub fn velocity_at(&self, t: usize, bary: [f64; 3]) -> Vec3 {
        if let Some(nv) = &self.node_velocity {
            let v = &nv[t];
            return [0, 1, 2].map(|i| bary[0] * v[0][i] + bary[1] * v[1][i] + bary[2] * v[2][i]);
        }
        let v = match (self.velocity, &self.surface_velocity) {
            (Some(v), _) => v,
            (None, Some(per_tri)) => per_tri[t],
            (None, None) => return [0.0; 3],
        };
        [0, 1, 2].map(|i| bary[0] * v[i] + bary[1] * v[i] + bary[2] * v[i])
    }

    /// `surface_vel VX VY VZ` (FixMeshSurface::setVel): every node of a triangle moves with the
    /// velocity's part in the triangle's plane, scaled back to the full speed; the nodes stay.
    pub fn set_surface_velocity(&mut self, v: Vec3) {
        let speed = mag(v);
        self.surface_velocity = Some(
            self.tris
                .iter()
                .map(|t| {
                    let tangential = remove_normal(v, t.normal);
                    if mag(tangential) > 0.0 {
                        let unit = div(tangential, mag(tangential));
                        [unit[0] * speed, unit[1] * speed, unit[2] * speed]
                    } else {
                        tangential
                    }
                })
                .collect(),
        );
    }

    /// The first corner sharper than the curvature (SurfaceMesh::qualityCheck: the cosine of
    /// its angle, −e_k · e_(k+2), above `curvature`): the triangle's STL line and the angle's
    /// cosine.
    pub fn sharp_corner(&self) -> Option<(usize, f64)> {
        self.tris.iter().find_map(|t| {
            (0..3).map(|k| -dot(t.edge_vec[k], t.edge_vec[(k + 2) % 3])).find(|&c| c > self.curvature).map(|c| (t.line, c))
        })
    }

    /// `surface_ang_vel origin O axis A omega W` (FixMeshSurface::setAngVel): every node moves
    /// with the part in its triangle's plane of −ω (node − O) × â, scaled back to that
    /// vector's length; the nodes stay.
    pub fn set_surface_spin(&mut self, origin: Vec3, axis: Vec3, omega: f64) {
        let unit = div(axis, mag(axis));
        self.node_velocity = Some(
            self.tris
                .iter()
                .map(|t| {
                    t.node.map(|n| {
                        let tang = cross(sub(n, origin), unit);
                        let u = [-omega * tang[0], -omega * tang[1], -omega * tang[2]];
                        let scp = dot(u, t.normal);
                        let v = [u[0] - t.normal[0] * scp, u[1] - t.normal[1] * scp, u[2] - t.normal[2] * scp];
                        let speed = mag(u);
                        if mag(v) > 0. {
                            let v = div(v, mag(v));
                            [speed * v[0], speed * v[1], speed * v[2]]
                        } else {
                            v
                        }
                    })
                })
                .collect(),
        );
    }

    /// Whether every triangle lies in the plane of its neighbours (SurfaceMesh::isPlanar, the
    /// test an insertion face must pass).
    pub fn is_planar(&self) -> bool {
        self.tris.iter().all(|t| t.neighbours.iter().all(|&j| dot(t.normal, self.tris[j].normal).abs() > self.curvature))
    }

    /// A random point on the mesh (TriMesh::generateRandomOwnedGhost): a triangle by area
    /// from the mesh's stream, then barycentric coordinates uniform on it.
    pub fn random_point(&mut self) -> Vec3 {
        let acc = &self.area_acc;
        let r = self.random.uniform() * acc[acc.len() - 1];
        let chosen = search_by_area(acc, r, 0, acc.len() - 1);
        let (u, v) = loop {
            let u = self.random.uniform();
            let v = self.random.uniform();
            if u + v <= 1.0 {
                break (u, v);
            }
        };
        let (b0, b1, b2) = (1.0 - u - v, v, u);
        let n = &self.tris[chosen].node;
        [0, 1, 2].map(|d| b0 * n[0][d] + b1 * n[1][d] + b2 * n[2][d])
    }

    /// Whether `p` lies on a triangle, within round-off (SurfaceMesh::isOnSurface with
    /// TriMesh::isInElement).
    pub fn is_on_surface(&self, p: Vec3) -> bool {
        self.tris.iter().any(|t| {
            let v0 = sub(t.node[2], t.node[0]);
            let v1 = sub(t.node[1], t.node[0]);
            let v2 = sub(p, t.node[0]);
            let (d00, d01, d02, d11, d12) = (dot(v0, v0), dot(v0, v1), dot(v0, v2), dot(v1, v1), dot(v1, v2));
            let inv = 1.0 / (d00 * d11 - d01 * d01);
            let u = (d11 * d02 - d01 * d12) * inv;
            let v = (d00 * d12 - d01 * d02) * inv;
            u > -SMALL && v > -SMALL && u + v < 1.0 + SMALL
        })
    }

    /// The bounding box of the nodes, m.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for t in &self.tris {
            for n in &t.node {
                for d in 0..3 {
                    lo[d] = lo[d].min(n[d]);
                    hi[d] = hi[d].max(n[d]);
                }
            }
        }
        (lo, hi)
    }

    /// Whether any node moved more than half the skin since the last neighbour build.
    pub fn moved_too_far(&self, skin: f64) -> bool {
        if !self.moving {
            return false;
        }
        if self.nodes_at_build.len() != self.tris.len() {
            return true;
        }
        let trigger = 0.25 * skin * skin;
        self.tris.iter().zip(&self.nodes_at_build).any(|(t, old)| {
            (0..3).any(|k| {
                let d = sub(t.node[k], old[k]);
                dot(d, d) > trigger
            })
        })
    }

    pub fn store_nodes(&mut self) {
        self.nodes_at_build = self.tris.iter().map(|t| t.node).collect();
    }

    /// Start of a step's force evaluation (mesh_module_stress pre_force).
    ///
    /// At a run's set-up (`step` false) LIGGGHTS' stress module is not called before the
    /// forces (it has no setup_pre_force): the totals keep the last step's and the set-up's
    /// forces add to them, so the thermo row of a second run's set-up shows them doubled.
    pub fn begin_forces(&mut self, step: bool) {
        if step {
            self.force_old = self.force;
            self.torque_old = self.torque;
            self.force = [0.0; 3];
            self.torque = [0.0; 3];
            self.updated = false;
        }
        if self.stress {
            // Per-triangle forces and this step's wear are reverse-communicated properties,
            // which LIGGGHTS clears before every force evaluation.
            self.tri_force.clear();
            self.tri_force.resize(self.tris.len(), [0.0; 3]);
            if let Some(w) = self.wear.as_mut() {
                w.step.clear();
                w.step.resize(self.tris.len(), 0.0);
            }
        }
    }

    /// A particle pushed triangle `t` (MeshModuleStress::add_particle_contribution): at `x`
    /// with velocity `v` and type `kind`; `force_on_particle` is what the contact added to the
    /// particle's force, `delta` the vector from its centre to the contact point, `v_wall` the
    /// mesh's velocity there.
    #[allow(clippy::too_many_arguments)]
    pub fn add_contribution(&mut self, t: usize, x: Vec3, v: Vec3, kind: u32, delta: Vec3, force_on_particle: Vec3, v_wall: Vec3, dt: f64) {
        if !self.stress {
            return;
        }
        let frc = [-force_on_particle[0], -force_on_particle[1], -force_on_particle[2]];
        let contact = [x[0] + delta[0], x[1] + delta[1], x[2] + delta[2]];
        if let Some(f) = self.tri_force.get_mut(t) {
            *f = [f[0] + frc[0], f[1] + frc[1], f[2] + frc[2]];
        }
        self.force = [self.force[0] + frc[0], self.force[1] + frc[1], self.force[2] + frc[2]];
        let arm = sub(contact, self.reference_point);
        let torque = cross(arm, frc);
        self.torque = [self.torque[0] + torque[0], self.torque[1] + torque[1], self.torque[2] + torque[2]];
        let Some(wear) = self.wear.as_mut() else { return };
        let tri = &self.tris[t];
        let c = sub(contact, x);
        let v_rel = sub(v, v_wall);
        if dot(c, v_rel) < 0.0 {
            return;
        }
        let speed = mag(v_rel);
        if 0.0000001 > speed {
            return;
        }
        let sin_gamma = (dot(v_rel, tri.normal).abs() / speed).min(1.0);
        let cos_gamma = (mag(cross(v_rel, tri.normal)).abs() / speed).min(1.0);
        let mut e = if cos_gamma < 0.0001 || 3.0 * sin_gamma > cos_gamma {
            0.33333 * cos_gamma * cos_gamma
        } else {
            2.0 * sin_gamma * cos_gamma - 3.0 * sin_gamma * sin_gamma
        };
        e *= 2.0 * wear.k_finnie[kind as usize - 1] * speed * mag(frc);
        if let Some(s) = wear.step.get_mut(t) {
            *s += e * dt / tri.area();
        }
    }

    /// The moving state a restart keeps: node positions, centres and bounding radii exactly
    /// as the run left them (translations accumulate rounding), the reference point, and the
    /// force/torque totals (LIGGGHTS' mesh restart data: nodes, p_ref).
    pub fn save_state(&self, w: &mut crate::codec::Writer) {
        w.u64(self.tris.len() as u64);
        for t in &self.tris {
            for n in t.node {
                w.vec3(n);
            }
            w.vec3(t.center);
            w.f64(t.r_bound);
        }
        w.vec3(self.reference_point);
        for v in [self.force, self.torque, self.force_old, self.torque_old] {
            w.vec3(v);
        }
        w.bool(self.updated);
        // `wear finnie`: the sums so far (LIGGGHTS restarts its "wear" property).
        if let Some(wear) = &self.wear {
            w.u64(wear.total.len() as u64);
            for &v in &wear.total {
                w.f64(v);
            }
        }
    }

    /// Take the state [`Mesh::save_state`] wrote; the mesh must have the same triangles.
    pub fn load_state(&mut self, r: &mut crate::codec::Reader) -> Result<(), String> {
        let n = r.u64()? as usize;
        if n != self.tris.len() {
            return Err(format!(
                "Incompatible mesh restart data - mesh {} has {} triangles, the restart file {n}",
                self.fix_id,
                self.tris.len()
            ));
        }
        for t in &mut self.tris {
            for k in 0..3 {
                t.node[k] = r.vec3()?;
            }
            t.center = r.vec3()?;
            t.r_bound = r.f64()?;
        }
        self.reference_point = r.vec3()?;
        self.force = r.vec3()?;
        self.torque = r.vec3()?;
        self.force_old = r.vec3()?;
        self.torque_old = r.vec3()?;
        self.updated = r.bool()?;
        if let Some(wear) = self.wear.as_mut() {
            let n = r.u64()? as usize;
            wear.total = (0..n).map(|_| r.f64()).collect::<Result<_, _>>()?;
        }
        self.nodes_at_build.clear();
        Ok(())
    }

    /// End of the step (final_integrate): the totals are complete, the step's wear is added,
    /// and the triangles' stresses are |F·n| / A and |F − (F·n) n| / A.
    pub fn finish_forces(&mut self) {
        self.updated = true;
        if !self.stress || self.tri_force.len() != self.tris.len() {
            return;
        }
        if let Some(w) = self.wear.as_mut() {
            w.total.resize(self.tris.len(), 0.0);
            for (total, step) in w.total.iter_mut().zip(w.step.iter_mut()) {
                *total += *step;
                *step = 0.0;
            }
        }
        self.sigma_n.resize(self.tris.len(), 0.0);
        self.sigma_t.resize(self.tris.len(), 0.0);
        for (k, t) in self.tris.iter().enumerate() {
            let inv_area = 1.0 / t.area();
            let f = self.tri_force[k];
            let n = t.normal;
            self.sigma_n[k] = dot(f, n).abs() * inv_area;
            self.sigma_t[k] = mag(remove_normal(f, n)).abs() * inv_area;
        }
    }

    /// The fix's global vector, 1-based: force 1–3, torque 4–6, reference point 7–9.
    pub fn vector(&self, index: usize) -> Result<f64, String> {
        let (f, t) = if self.updated { (self.force, self.torque) } else { (self.force_old, self.torque_old) };
        match index {
            1..=3 => Ok(f[index - 1]),
            4..=6 => Ok(t[index - 4]),
            7..=9 => Ok(self.reference_point[index - 7]),
            _ => Err(format!("fix {} has a global vector of 9 values, index {index} is out of range", self.fix_id)),
        }
    }
}

/// The unit quaternion of a rotation by `angle` (rad) about `axis` (MultiNodeMesh::rotate:
/// the axis normalised as vectorScalarDiv3D does).
pub fn rotation(axis: Vec3, angle: f64) -> [f64; 4] {
    let unit = div(axis, mag(axis));
    let (c, s) = ((angle * 0.5).cos(), (angle * 0.5).sin());
    [c, unit[0] * s, unit[1] * s, unit[2] * s]
}

/// MathExtraLiggghts::vec_quat_rotate: q (0, v) q*, with MathExtra::quatquat's products.
pub fn quat_rotate(q: [f64; 4], v: Vec3) -> Vec3 {
    let mul = |a: [f64; 4], b: [f64; 4]| -> [f64; 4] {
        [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
            a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1],
        ]
    };
    let r = mul(mul(q, [0.0, v[0], v[1], v[2]]), [q[0], -q[1], -q[2], -q[3]]);
    [r[1], r[2], r[3]]
}

/// `wear finnie` (mesh_module_stress.cpp): Finnie's erosion, per triangle.
#[derive(Clone, Debug, Default)]
pub struct Wear {
    /// `k_finnie` of the mesh's wall type with each particle type (index type − 1).
    pub k_finnie: Vec<f64>,
    /// This step's increments, and the sums so far (per triangle).
    pub step: Vec<f64>,
    pub total: Vec<f64>,
}

/// SurfaceMesh::searchElementByAreaAcc: the triangle whose accumulated-area interval holds
/// `area`, by bisection.
fn search_by_area(acc: &[f64], area: f64, lo: usize, hi: usize) -> usize {
    if (lo < 1 || area > acc[lo - 1]) && area <= acc[lo] {
        return lo;
    }
    if (hi < 1 || area > acc[hi - 1]) && area <= acc[hi] {
        return hi;
    }
    let mid = (lo + hi) / 2;
    if mid == lo || mid == hi {
        // Only reachable through round-off at an interval's end; LIGGGHTS recurses forever.
        return if area > acc[mid] { hi } else { lo };
    }
    if area > acc[mid] {
        search_by_area(acc, area, mid, hi)
    } else {
        search_by_area(acc, area, lo, mid)
    }
}

/// LIGGGHTS' compDouble.
fn comp_double(a: f64, b: f64, prec: f64) -> bool {
    if a == b {
        return true;
    }
    if b == 0.0 {
        return a < prec && a > -prec;
    }
    let x = a - b;
    x < prec && x > -prec
}

/// calcDist: delta = closest − p, and |p − closest|.
#[inline(always)]
fn dist(p: Vec3, closest: Vec3, delta: &mut Vec3) -> f64 {
    *delta = sub(closest, p);
    let d = sub(p, closest);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Mesh {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plane.stl");
        std::fs::write(
            &path,
            "solid plane\n\
             facet normal 0 0 1\n outer loop\n  vertex -1 -1 0\n  vertex 1 -1 0\n  vertex 1 1 0\n endloop\nendfacet\n\
             facet normal 0 0 1\n outer loop\n  vertex -1 -1 0\n  vertex 1 1 0\n  vertex -1 1 0\n endloop\nendfacet\n\
             endsolid plane\n",
        )
        .unwrap();
        let mut m = Mesh::read_stl(path.to_str().unwrap(), "m", 1).unwrap();
        m.build_topology();
        m
    }

    #[test]
    fn coplanar_shared_edge_is_inactive_on_both_sides() {
        let m = square();
        // Edge 2 of triangle 0 (node 2 → node 0) and edge 0 of triangle 1 (node 0 → node 1)
        // are the diagonal.
        assert!(!m.tris[0].edge_active[2]);
        assert!(!m.tris[1].edge_active[0]);
        assert!(m.tris[0].edge_active[0] && m.tris[0].edge_active[1]);
        // Shared corners are active on the higher ID only.
        assert!(!m.tris[0].corner_active[0] && m.tris[1].corner_active[0]);
        assert!(m.tris[0].corner_active[1]);
    }

    #[test]
    fn sphere_on_the_diagonal_gets_one_face_contact() {
        let m = square();
        let c0 = m.resolve(0, [0.3, 0.3, 0.5], 0.6);
        let c1 = m.resolve(1, [0.3, 0.3, 0.5], 0.6);
        // Both see a face contact within precision; the wall's coplanar check keeps one.
        assert_eq!((c0.bary_sign, c1.bary_sign), (7, 7));
        assert!((c0.gap + 0.1).abs() < 1e-15);
        assert!(m.coplanar_node_neighbours(0, 1));
    }

    /// The cheap pre-test never rejects a sphere the full test finds touching, and rejects
    /// most of those far off (a lattice of centres around the square, three radii).
    #[test]
    fn may_touch_rejects_only_spheres_resolve_finds_apart() {
        let m = square();
        let (mut rejected, mut total) = (0, 0);
        for radius in [0.05, 0.3, 1.0] {
            for ix in -30..=30 {
                for iy in -30..=30 {
                    for iz in -12..=12 {
                        let c = [ix as f64 * 0.1, iy as f64 * 0.1, iz as f64 * 0.1];
                        for t in 0..2 {
                            total += 1;
                            if !m.may_touch(t, c, radius) {
                                rejected += 1;
                                assert!(m.resolve(t, c, radius).gap > 0.0, "triangle {t}, centre {c:?}, radius {radius}");
                            }
                        }
                    }
                }
            }
        }
        assert!(rejected > total / 2, "{rejected} of {total} rejected");
    }

    #[test]
    fn inactive_edge_contact_is_skipped() {
        let m = square();
        // Beyond the diagonal, outside triangle 0: its nearest feature is the inactive edge.
        let c = m.resolve(0, [-0.5, 0.5, 0.1], 0.2);
        assert_eq!(c.gap, LARGE - 0.2);
        let c = m.resolve(1, [-0.5, 0.5, 0.1], 0.2);
        assert_eq!(c.bary_sign, 7);
    }

    #[test]
    fn outer_edge_contact() {
        let m = square();
        let c = m.resolve(0, [0.0, -1.1, 0.0], 0.2);
        assert!((c.gap + 0.1).abs() < 1e-12, "{c:?}");
        assert!((c.delta[1] - 0.1).abs() < 1e-12);
    }

    #[test]
    fn stress_vector_reports_the_last_complete_step() {
        let mut m = square();
        m.stress = true;
        m.reference_point = [0.0, 0.0, 1.0];
        m.begin_forces(true);
        m.add_contribution(0, [1.0, 0.0, 0.5], [0.0; 3], 1, [0.0, 0.0, -0.5], [0.0, 0.0, 2.0], [0.0; 3], 1e-6);
        assert_eq!(m.vector(3).unwrap(), 0.0);
        m.finish_forces();
        assert_eq!(m.vector(3).unwrap(), -2.0);
        // r = (1, 0, -1), F = (0, 0, -2): τ = r × F = (0, 2, 0).
        assert_eq!(m.vector(5).unwrap(), 2.0);
        assert_eq!(m.vector(9).unwrap(), 1.0);
        // A run's set-up adds onto the last step's totals (LIGGGHTS' stress module has no
        // setup_pre_force).
        m.begin_forces(false);
        m.add_contribution(0, [1.0, 0.0, 0.5], [0.0; 3], 1, [0.0, 0.0, -0.5], [0.0, 0.0, 2.0], [0.0; 3], 1e-6);
        assert_eq!(m.vector(3).unwrap(), -4.0);
    }

    #[test]
    fn a_load_time_rotation_turns_the_nodes_and_a_quarter_turn_about_z_swaps_x_and_y() {
        let mut m = square();
        let before: Vec<[Vec3; 3]> = m.tris.iter().map(|t| t.node).collect();
        m.rotate_at_load([0.0, 0.0, 2.0], 90.0);
        for (t, old) in m.tris.iter().zip(&before) {
            for k in 0..3 {
                // (x, y) → (−y, x), to LIGGGHTS' π of 3.14159265.
                assert!((t.node[k][0] + old[k][1]).abs() < 1e-8 && (t.node[k][1] - old[k][0]).abs() < 1e-8, "{:?} from {:?}", t.node[k], old[k]);
                assert_eq!(t.node[k][2], old[k][2]);
            }
        }
    }

    #[test]
    fn surface_velocity_is_the_tangential_part_at_full_speed() {
        let mut m = square();
        m.set_surface_velocity([3.0, 0.0, 4.0]);
        let n = m.tris[0].normal;
        let v = m.velocity_at(0, [1.0, 0.0, 0.0]);
        assert!((dot(v, n)).abs() < 1e-12, "{v:?} is not in the plane of {n:?}");
        assert!((mag(v) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn random_points_lie_on_the_mesh_and_cover_both_triangles_by_area() {
        let mut m = square();
        let mut hits = [0usize; 2];
        for _ in 0..2000 {
            let p = m.random_point();
            assert!(m.is_on_surface(p), "{p:?}");
            let c0 = m.tris[0].center;
            let c1 = m.tris[1].center;
            let d = |c: Vec3| dot(sub(p, c), sub(p, c));
            hits[(d(c1) < d(c0)) as usize] += 1;
        }
        assert!(hits[0] > 800 && hits[1] > 800, "{hits:?}");
    }
}
