//! The document: the scene being edited and what the panel holds for it
//! (model kind, surface parameters, texture name, transparency, the Z
//! depth), with an undo/redo stack of whole states and a dirty flag. It
//! knows nothing of egui, so tests drive it directly.

use std::path::{Path, PathBuf};

use txtmp_core::glam::DVec3;
use txtmp_core::io::model_file::{read_model_file, write_model_file};
use txtmp_core::mesh::{Geometry, Model, Shape, Transform, TriangleMesh};
use txtmp_core::scene::{Layer, Mapping, SceneModel, TextureSource};
use txtmp_core::{Error, ParamError, Scene};

use crate::params::SurfaceParams;

/// The GEOMETRIC MODEL choice: what canvas clicks build (thesis A.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A triangle mesh built one triangle at a time.
    Mesh,
    /// A Bézier surface from control points.
    Bezier,
    /// A B-spline surface from control points.
    BSpline,
    /// A superquadric from the surface parameters.
    Superquadric,
}

impl Kind {
    /// Every kind, in the panel's order.
    pub const ALL: [Kind; 4] = [Kind::Mesh, Kind::Bezier, Kind::BSpline, Kind::Superquadric];

    /// The panel's label.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Kind::Mesh => "Triangle mesh",
            Kind::Bezier => "Bézier",
            Kind::BSpline => "B-spline",
            Kind::Superquadric => "Superquadric",
        }
    }

    /// The kind a geometry belongs to.
    #[must_use]
    pub fn of(g: &Geometry) -> Kind {
        match g {
            Geometry::Mesh(_) => Kind::Mesh,
            Geometry::Bezier(_) => Kind::Bezier,
            Geometry::BSpline(_) => Kind::BSpline,
            _ => Kind::Superquadric,
        }
    }
}

/// Everything an undo restores.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// The scene: models, layers, camera, light, options.
    pub scene: Scene,
    /// The model edits apply to.
    pub selected: Option<usize>,
    /// What canvas clicks build.
    pub kind: Kind,
    /// SET S-PARS values.
    pub params: SurfaceParams,
    /// Control points placed so far, or the first triangle's corners.
    pub pending: Vec<DVec3>,
    /// TEXTURE FILE NAME: the texture new models and layers get.
    pub texture: TextureSource,
    /// TRANSPARENCY of the layer the next T-MAP adds (0: replace).
    pub transparency: f64,
    /// The Z slider: how far the viewer and the working plane have moved
    /// along the line of sight from where the scene put them.
    pub depth: f64,
}

/// The scene being edited, with undo and redo.
#[derive(Debug)]
pub struct Document {
    state: State,
    /// Identity of `state`'s content: a new one for every edit.
    id: u64,
    next_id: u64,
    saved_id: u64,
    /// Bumped on every change, undo included (the canvas redraws on it).
    revision: u64,
    undo: Vec<(String, State, u64)>,
    redo: Vec<(String, State, u64)>,
    /// The label of a live edit (a drag) still open: its steps merge.
    live: Option<String>,
    /// Where the document was loaded from or saved to.
    pub path: Option<PathBuf>,
}

/// How many edits undo remembers.
const UNDO_DEPTH: usize = 200;

impl Document {
    /// A document on `scene`, not dirty.
    #[must_use]
    pub fn new(scene: Scene) -> Self {
        let selected = (!scene.models.is_empty()).then_some(0);
        let kind = scene
            .models
            .first()
            .map_or(Kind::Superquadric, |m| Kind::of(&m.model.geometry));
        let params = scene
            .models
            .first()
            .map_or_else(SurfaceParams::default, |m| {
                SurfaceParams::default().taking(&m.model.geometry)
            });
        let texture = scene.models.first().and_then(|m| m.layers.last()).map_or(
            TextureSource::Checker {
                size: 256,
                checks: 8,
            },
            |l| l.texture.clone(),
        );
        Self {
            state: State {
                scene,
                selected,
                kind,
                params,
                pending: Vec::new(),
                texture,
                transparency: 0.0,
                depth: 0.0,
            },
            id: 0,
            next_id: 1,
            saved_id: 0,
            revision: 0,
            undo: Vec::new(),
            redo: Vec::new(),
            live: None,
            path: None,
        }
    }

    /// The current state.
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.state.scene
    }

    /// Whether there are changes since the last load or save.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.id != self.saved_id
    }

    /// A number that changes whenever the state does.
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The label of the edit undo would take back.
    #[must_use]
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|(l, _, _)| l.as_str())
    }

    /// The label of the edit redo would make again.
    #[must_use]
    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|(l, _, _)| l.as_str())
    }

    /// Applies `f` as one undoable edit named `label`; an `f` that changes
    /// nothing leaves no undo step. Returns what `f` returned.
    pub fn edit<R>(&mut self, label: &str, f: impl FnOnce(&mut State) -> R) -> R {
        self.live = None;
        let before = self.state.clone();
        let r = f(&mut self.state);
        self.commit(label, before);
        r
    }

    /// Like [`Document::edit`], but every call until [`Document::end_live`]
    /// (or another edit) merges into one undo step: for drags.
    pub fn edit_live<R>(&mut self, label: &str, f: impl FnOnce(&mut State) -> R) -> R {
        if self.live.as_deref() == Some(label) {
            let before = self.state.clone();
            let r = f(&mut self.state);
            if self.state != before {
                self.id = self.next_id;
                self.next_id += 1;
                self.revision += 1;
            }
            return r;
        }
        let r = self.edit(label, f);
        self.live = Some(label.to_owned());
        r
    }

    /// Closes a live edit.
    pub fn end_live(&mut self) {
        self.live = None;
    }

    fn commit(&mut self, label: &str, before: State) {
        if self.state == before {
            return;
        }
        self.undo.push((label.to_owned(), before, self.id));
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.id = self.next_id;
        self.next_id += 1;
        self.revision += 1;
    }

    /// Takes back the last edit; false if there was none.
    pub fn undo(&mut self) -> bool {
        self.step(true)
    }

    /// Makes the last undone edit again; false if there was none.
    pub fn redo(&mut self) -> bool {
        self.step(false)
    }

    /// Moves one state back (undo) or forward (redo) in the history.
    fn step(&mut self, back: bool) -> bool {
        self.live = None;
        let (from, to) = if back {
            (&mut self.undo, &mut self.redo)
        } else {
            (&mut self.redo, &mut self.undo)
        };
        let Some((label, state, id)) = from.pop() else {
            return false;
        };
        let now = std::mem::replace(&mut self.state, state);
        to.push((label, now, self.id));
        self.id = id;
        self.revision += 1;
        true
    }

    /// Replaces the whole document (LOAD of a scene): a fresh history, not
    /// dirty.
    pub fn replace(&mut self, scene: Scene, path: Option<PathBuf>) {
        let revision = self.revision + 1;
        *self = Self::new(scene);
        self.revision = revision;
        self.path = path;
    }

    /// Marks the current state as saved.
    pub fn mark_saved(&mut self, path: &Path) {
        self.saved_id = self.id;
        self.path = Some(path.to_owned());
    }

    /// The selected model, if any.
    #[must_use]
    pub fn selected(&self) -> Option<&SceneModel> {
        self.state
            .selected
            .and_then(|k| self.state.scene.models.get(k))
    }

    /// The scene as the renderer and files see it: models with an empty
    /// mesh (a valid state while building one) left out.
    #[must_use]
    pub fn render_scene(&self) -> Scene {
        let mut scene = self.state.scene.clone();
        scene.models.retain(|m| !is_empty_mesh(&m.model.geometry));
        scene
    }

    /// A new model of `geometry` with the current texture, placed at the
    /// surface parameters' initial location; it becomes the selected one.
    fn add_model(state: &mut State, geometry: Geometry) {
        let mut model = Model::new(geometry);
        if state.params.location != DVec3::ZERO {
            model
                .transform
                .push(Transform::Translate(state.params.location));
        }
        state.scene.models.push(SceneModel {
            name: None,
            model,
            material: txtmp_core::scene::Material::default(),
            layers: vec![Layer::new(state.texture.clone())],
        });
        state.selected = Some(state.scene.models.len() - 1);
    }

    /// GEOMETRIC MODEL: switches what the canvas builds; points placed for
    /// the old kind are dropped.
    pub fn set_kind(&mut self, kind: Kind) {
        self.edit("Geometric model", |s| {
            if s.kind != kind {
                s.kind = kind;
                s.pending.clear();
            }
        });
    }

    /// SET S-PARS: checks `params` and applies them to the selected model
    /// of the matching kind (and to models made from now on).
    ///
    /// # Errors
    /// The first invalid field; nothing changes.
    pub fn apply_params(&mut self, params: SurfaceParams) -> Result<(), ParamError> {
        params.check(self.state.kind)?;
        let selected = self.selected().map(|m| m.model.geometry.clone());
        let updated = selected.map(|g| params.apply_to(&g)).transpose()?;
        self.edit("Set surface parameters", |s| {
            s.params = params;
            if let (Some(k), Some(Some(g))) = (s.selected, updated) {
                s.scene.models[k].model.geometry = g;
            }
            let need = s.params.control_count();
            if s.kind != Kind::Mesh && s.pending.len() >= need {
                s.pending.clear();
            }
        });
        Ok(())
    }

    /// Right button with Bézier or B-spline: one more control point (world
    /// space). The last of rows × columns makes the surface, which becomes
    /// a new model; its rows are reversed if need be so that it faces
    /// `eye` (else culling would hide it). Returns whether it did.
    pub fn add_control_point(&mut self, p: DVec3, eye: DVec3) -> bool {
        self.edit("Add control point", |s| {
            s.pending.push(p);
            if s.pending.len() < s.params.control_count() {
                return false;
            }
            let mut points = std::mem::take(&mut s.pending);
            let cols = s.params.control[1] as usize;
            if cols >= 2 && points.len() >= 2 * cols && faces_away(&points, cols, eye) {
                let rows: Vec<Vec<DVec3>> =
                    points.chunks(cols).rev().map(<[DVec3]>::to_vec).collect();
                points = rows.concat();
            }
            match s.params.surface(s.kind, &points) {
                Ok(g) => {
                    // The points are in the world: no initial location.
                    let location = std::mem::take(&mut s.params.location);
                    Self::add_model(s, g);
                    s.params.location = location;
                    true
                }
                Err(_) => false,
            }
        })
    }

    /// Moves control point `index` (row by row) of model `model` to the
    /// world position `p`; a live edit, so a drag is one undo step.
    ///
    /// # Errors
    /// A model that is not a control-point surface, an index out of range,
    /// or a position the model's transformation cannot take back.
    pub fn move_control_point(
        &mut self,
        model: usize,
        index: usize,
        p: DVec3,
    ) -> Result<(), String> {
        let m = self.state.scene.models.get(model).ok_or("no such model")?;
        let object = m.model.world_from_object().inverse().transform_point3(p);
        if !object.is_finite() {
            return Err("the model's transformation cannot be inverted".into());
        }
        let geometry = crate::params::with_point(&m.model.geometry, index, object)?;
        self.edit_live("Move control point", |s| {
            s.scene.models[model].model.geometry = geometry;
        });
        Ok(())
    }

    /// Left clicks before the first triangle: its corners (world space);
    /// the third makes a mesh, wound to face `eye`. Returns the number of
    /// corners placed so far (0 once the triangle is made).
    pub fn add_corner(&mut self, p: DVec3, eye: DVec3) -> usize {
        self.edit("Add triangle corner", |s| {
            s.pending.push(p);
            if s.pending.len() < 3 {
                return s.pending.len();
            }
            let [a, mut b, mut c] = [s.pending[0], s.pending[1], s.pending[2]];
            s.pending.clear();
            if (b - a).cross(c - a).dot(eye - a) < 0.0 {
                std::mem::swap(&mut b, &mut c);
            }
            let into = s.selected.filter(|&k| {
                matches!(&s.scene.models[k].model.geometry, Geometry::Mesh(m) if m.triangles.is_empty())
                    && s.scene.models[k].model.transform.is_empty()
            });
            match into {
                Some(k) => {
                    if let Geometry::Mesh(m) = &mut s.scene.models[k].model.geometry {
                        *m = TriangleMesh::new();
                        m.add_triangle(a, b, c);
                    }
                }
                None => {
                    let mut m = TriangleMesh::new();
                    m.add_triangle(a, b, c);
                    let location = std::mem::take(&mut s.params.location);
                    Self::add_model(s, Geometry::Mesh(m));
                    s.params.location = location;
                }
            }
            0
        })
    }

    /// The selected model's mesh, when it is a mesh with a triangle and no
    /// transformation (the canvas works in world space).
    #[must_use]
    pub fn attachable_mesh(&self) -> Option<&TriangleMesh> {
        let m = self.selected()?;
        match &m.model.geometry {
            Geometry::Mesh(mesh) if !mesh.triangles.is_empty() && m.model.transform.is_empty() => {
                Some(mesh)
            }
            _ => None,
        }
    }

    /// Left-button release: a triangle joining `p` to the nearest free
    /// edge of the selected mesh (thesis A.2). Returns whether one was
    /// added.
    pub fn attach(&mut self, p: DVec3) -> bool {
        if self.attachable_mesh().is_none() {
            return false;
        }
        self.edit("Add triangle", |s| {
            let k = s.selected.unwrap_or(0);
            match &mut s.scene.models[k].model.geometry {
                Geometry::Mesh(m) => m.attach(p).is_some(),
                _ => false,
            }
        })
    }

    /// Middle button: removes the last triangle of the selected mesh (or
    /// the last corner placed). Returns whether anything was removed.
    pub fn remove_last_triangle(&mut self) -> bool {
        self.edit("Remove triangle", |s| {
            if s.kind == Kind::Mesh && s.pending.pop().is_some() {
                return true;
            }
            let Some(k) = s.selected else { return false };
            match &mut s.scene.models[k].model.geometry {
                Geometry::Mesh(m) => m.remove_last(),
                _ => false,
            }
        })
    }

    /// The superquadric menu: a superquadric of `shape` from the surface
    /// parameters. It replaces the selected superquadric (keeping its
    /// layers and placement) or becomes a new model.
    ///
    /// # Errors
    /// Invalid surface parameters; nothing changes.
    pub fn set_superquadric(&mut self, shape: Shape) -> Result<(), ParamError> {
        let q = self.state.params.superquadric(shape);
        q.validate()?;
        self.edit("Superquadric", |s| {
            s.kind = Kind::Superquadric;
            match s.selected {
                Some(k) if Kind::of(&s.scene.models[k].model.geometry) == Kind::Superquadric => {
                    s.scene.models[k].model.geometry = Geometry::Superquadric(q);
                }
                _ => Self::add_model(s, Geometry::Superquadric(q)),
            }
        });
        Ok(())
    }

    /// TRANSFORMATIONS: appends `step` to the selected model.
    ///
    /// # Errors
    /// An invalid step or no model to transform; nothing changes.
    pub fn transform(&mut self, step: Transform) -> Result<(), String> {
        step.validate().map_err(|e| e.to_string())?;
        let k = self.state.selected.ok_or("no model is selected")?;
        let mut model = self.state.scene.models[k].model.clone();
        model.transform.push(step);
        model.validate().map_err(|e| e.to_string())?;
        self.edit("Transformation", |s| {
            s.scene.models[k].model = model;
        });
        Ok(())
    }

    /// CLEAR: no models, nothing pending.
    pub fn clear(&mut self) {
        self.edit("Clear", |s| {
            s.scene.models.clear();
            s.selected = None;
            s.pending.clear();
        });
    }

    /// TEXTURE FILE NAME: `text` (an image path, `checker:…`,
    /// `zoneplate:…`, `sky:…` or a solid texture such as `marble:4`)
    /// becomes the texture of the selected model's top layer and of what
    /// is made next, once it loads (a solid texture sets the layer's
    /// mapping to `solid`).
    ///
    /// # Errors
    /// A name that does not parse or a file that does not load; nothing
    /// changes.
    pub fn set_texture(&mut self, text: &str) -> Result<(), String> {
        let source = texture_named(text)?;
        self.edit("Texture", |s| put_texture(s, source));
        Ok(())
    }

    /// A texture already at hand (the paint brush's canvas) on the
    /// selected model's top layer and for what is made next.
    ///
    /// # Errors
    /// No model is selected; nothing changes.
    pub fn set_texture_source(&mut self, source: TextureSource) -> Result<(), String> {
        self.state.selected.ok_or("no model is selected")?;
        self.edit("Texture from the paint brush", |s| put_texture(s, source));
        Ok(())
    }

    /// T-MAP with a transparency above 0: a further layer of the current
    /// texture over the selected model's layers (thesis fig. 5.8). Returns
    /// whether one was added.
    pub fn add_transparent_layer(&mut self) -> bool {
        if self.state.transparency <= 0.0 || self.state.selected.is_none() {
            return false;
        }
        self.edit("Transparent layer", |s| {
            let k = s.selected.unwrap_or(0);
            let mut layer = Layer::new(s.texture.clone());
            layer.transparency = s.transparency.clamp(0.0, 1.0);
            let layers = &mut s.scene.models[k].layers;
            if layers.len() < txtmp_core::limits::MAX_LAYERS {
                layers.push(layer);
                true
            } else {
                false
            }
        })
    }

    /// ADD BUMP LAYER: a bump layer of the texture named `text` (as the
    /// TEXTURE FILE NAME field says it) over the selected model's layers,
    /// [`DEFAULT_BUMP`] high.
    ///
    /// # Errors
    /// No model is selected, it has the most layers, the texture cannot
    /// be loaded or is a cube map (an environment has no heights); nothing
    /// changes.
    pub fn add_bump_layer(&mut self, text: &str) -> Result<(), String> {
        let k = self.state.selected.ok_or("no model is selected")?;
        let source = texture_named(text)?;
        if source.required_mapping() == Some(Mapping::Environment) {
            return Err(format!(
                "{source} is an environment: a bump layer needs heights on the surface"
            ));
        }
        if self.state.scene.models[k].layers.len() >= txtmp_core::limits::MAX_LAYERS {
            return Err("the model has the most layers".into());
        }
        self.edit("Bump layer", |s| {
            let mut layer = Layer::new(source);
            layer.bump = Some(DEFAULT_BUMP);
            s.scene.models[k].layers.push(layer);
        });
        Ok(())
    }

    /// The Z slider: moves the viewer and its target (and with them the
    /// working plane new points go on) to `depth` along the line of sight.
    pub fn set_depth(&mut self, depth: f64) {
        self.edit_live("Z depth", |s| {
            let cam = &mut s.scene.camera;
            let forward = (cam.target - cam.eye).normalize_or_zero();
            let shift = forward * (depth - s.depth);
            cam.eye += shift;
            cam.target += shift;
            s.depth = depth;
        });
    }

    /// LOAD: a scene (`.toml`) replaces the document; a model file
    /// (`.txm`) replaces the selected model's geometry and placement (or
    /// becomes a model). A failure changes nothing.
    ///
    /// # Errors
    /// The core's message, naming the file, line and field.
    pub fn load(&mut self, path: &Path) -> Result<(), Error> {
        if is_scene_path(path) {
            let scene = Scene::from_file(path)?;
            self.replace(scene, Some(path.to_owned()));
            return Ok(());
        }
        let model = read_model_file(path)?;
        self.edit("Load model", |s| {
            s.kind = Kind::of(&model.geometry);
            s.params = s.params.clone().taking(&model.geometry);
            s.pending.clear();
            match s.selected {
                Some(k) => s.scene.models[k].model = model,
                None => {
                    Self::add_model(s, model.geometry);
                    let k = s.scene.models.len() - 1;
                    s.scene.models[k].model.transform = model.transform;
                }
            }
        });
        Ok(())
    }

    /// SAVE: the whole scene (`.toml`) or the selected model (`.txm`),
    /// atomically.
    ///
    /// # Errors
    /// Nothing to save, or the core's write error; the file on disk is
    /// untouched.
    pub fn save(&mut self, path: &Path) -> Result<(), String> {
        if is_scene_path(path) {
            self.render_scene()
                .write_file(path)
                .map_err(|e| e.to_string())?;
        } else {
            let m = self.selected().ok_or("no model is selected to save")?;
            if is_empty_mesh(&m.model.geometry) {
                return Err("the mesh has no triangles yet".into());
            }
            write_model_file(path, &m.model).map_err(|e| e.to_string())?;
        }
        if is_scene_path(path) {
            self.mark_saved(path);
        }
        Ok(())
    }
}

/// `source` on the selected model's top layer (a layer if it has none)
/// and for the models made next.
/// The texture the TEXTURE FILE NAME field's `text` names, loaded once to
/// check it (a solid texture has nothing to load).
fn texture_named(text: &str) -> Result<TextureSource, String> {
    let source = TextureSource::parse(text.trim(), Path::new(".")).map_err(|e| e.to_string())?;
    if !matches!(source, TextureSource::Solid(_)) {
        source.texture().map_err(|e| e.to_string())?;
    }
    Ok(source)
}

/// The height of a new bump layer's white over its black, world units.
pub const DEFAULT_BUMP: f64 = 0.02;

fn put_texture(s: &mut State, source: TextureSource) {
    if let Some(k) = s.selected {
        let layers = &mut s.scene.models[k].layers;
        match layers.last_mut() {
            Some(top) => {
                if let Some(needed) = source.required_mapping() {
                    top.set_mapping(needed);
                    if needed == Mapping::Environment {
                        // An environment has no heights to bump with.
                        top.bump = None;
                    }
                }
                top.texture = source.clone();
            }
            None => layers.push(Layer::new(source.clone())),
        }
    }
    s.texture = source;
}

/// Whether the control grid `points` (`cols` a row) turns its back to
/// `eye`: its corners' u and v directions wind clockwise seen from there.
fn faces_away(points: &[DVec3], cols: usize, eye: DVec3) -> bool {
    let first = points[0];
    let along_u = points[cols - 1] - first;
    let along_v = points[points.len() - cols] - first;
    along_u.cross(along_v).dot(eye - first) < 0.0
}

/// Whether `g` is a mesh without triangles.
#[must_use]
pub fn is_empty_mesh(g: &Geometry) -> bool {
    matches!(g, Geometry::Mesh(m) if m.triangles.is_empty())
}

/// Whether `path` names a scene (`.toml`) rather than a model file.
#[must_use]
pub fn is_scene_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}
