//! Reading and writing ROM files (the layout is [`crate::rom::file`]'s): the tensor file is written first and the
//! header last, each atomically, so a header never names tensors that are not there; reading checks the model
//! ([`ReducedModel::check`]). Whole-model JSON files of schema version 1 are read as well.

use crate::output::write_atomic;
use crate::rom::file::{RomFormatError, RomJson, decode, encode, parse_json, tensor_file_name};
use crate::rom::model::{ReducedModel, RomCheckError};
use std::path::{Path, PathBuf};

/// Why a ROM file could not be read or written. Each names its file.
#[derive(Debug, thiserror::Error)]
pub enum RomFileError {
    /// The file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file is not text: a tensor file given instead of its header, say.
    #[error("{}: not a JSON ROM file (give the header, `.json`, not the tensor file)", path.display())]
    NotText { path: PathBuf },
    /// The file's text or bytes do not make a model.
    #[error("{}: {source}", path.display())]
    Format {
        path: PathBuf,
        source: RomFormatError,
    },
    /// The model's parts do not fit together.
    #[error("{}: inconsistent ROM file: {source}", path.display())]
    Inconsistent {
        path: PathBuf,
        source: RomCheckError,
    },
}

/// The tensor file written beside the header `path` (`rom.json` -> `rom.tensors.msgpack`).
pub fn tensor_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "rom".to_string());
    path.with_file_name(tensor_file_name(&name))
}

/// Write `rom` as the header `path` and the tensor file beside it ([`tensor_path`]); returns the tensor file.
pub fn write_rom(path: &Path, rom: &ReducedModel) -> Result<PathBuf, RomFileError> {
    let tensors = tensor_path(path);
    let name = tensors
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (header, bytes) = encode(rom, &name).map_err(|source| RomFileError::Format {
        path: path.to_path_buf(),
        source,
    })?;
    write_atomic(&tensors, &bytes).map_err(|source| RomFileError::Write {
        path: tensors.clone(),
        source,
    })?;
    write_atomic(path, header.as_bytes()).map_err(|source| RomFileError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(tensors)
}

/// Read a ROM file (a header and its tensor file, or a whole-model JSON file) and check its consistency.
pub fn read_rom(path: &Path) -> Result<ReducedModel, RomFileError> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|source| RomFileError::Read {
            path: p.to_path_buf(),
            source,
        })
    };
    let format = |source| RomFileError::Format {
        path: path.to_path_buf(),
        source,
    };
    let bytes = read(path)?;
    let text = std::str::from_utf8(&bytes).map_err(|_| RomFileError::NotText {
        path: path.to_path_buf(),
    })?;
    let rom = match parse_json(text).map_err(format)? {
        RomJson::Whole(rom) => *rom,
        RomJson::Header(header) => {
            let tensors = path.with_file_name(&header.tensors.file);
            let bytes = read(&tensors)?;
            decode(*header, &bytes).map_err(format)?
        }
    };
    rom.check().map_err(|source| RomFileError::Inconsistent {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(rom)
}
