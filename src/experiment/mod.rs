//! The files a study is made of: scenes and genomes now; experiments, runs and results as
//! they come. Every file is checked on reading and refused with a message naming the file,
//! the line and the field.

pub mod genome_file;
pub mod ron_file;
pub mod scene_file;

pub use ron_file::FileError;
pub use scene_file::load_scene;
