//! Integration tests of the library, a module per area.

mod bad_input;
mod charts;
mod colormap;
mod corpus;
mod environment;
mod files;
mod filters;
mod hand_mesh;
mod hostile;
mod patches;
mod quality;
mod repeated;
mod scenes;
mod solid;
mod spaces;
mod stability;
mod superquadric;
mod support;
mod templates;
