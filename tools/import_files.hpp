// The files assimp may open while it imports one model (docs/import.md §4,
// "Files the importer opens"): the model itself and regular files inside the
// model's folder, after symbolic links resolve. Every reader's references go
// through this (a glTF's buffers, glTF 1.0's, an OBJ's material libraries,
// whatever name a reader builds), so a FIFO, a device or a file elsewhere on
// the machine is never opened, whatever the format and whichever check
// before assimp missed it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <assimp/DefaultIOSystem.h>

namespace glint::tools {

class ImportFiles : public Assimp::DefaultIOSystem {
 public:
  // The model's path as the importer is given it; nullopt for a model read
  // from memory, which may open no file at all.
  explicit ImportFiles(const std::optional<std::filesystem::path>& model);

  // A file that does not exist is absent, as before (assimp then warns or
  // fails as it does without this). One that exists and may not be opened
  // is absent too, and refusal() says why.
  bool Exists(const char* file) const override;
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;

  // The first file refused, and why ("" when none was): the import fails
  // with it even when assimp went on without the file (an OBJ without its
  // material library). A refusal is forgotten once a file of the same name
  // is found inside the folder: assimp tries a relative name against the
  // working directory first and the model's folder after (a copy of an LWS
  // scene's object in the working directory failed the import).
  std::string refusal() const;

 private:
  // Whether `file` may be opened; records the refusal of one that exists.
  bool allowed(const char* file) const;

  struct Refused {
    std::string name;  // the file name, without its folder
    std::string why;
  };
  std::optional<std::filesystem::path> model_, folder_;  // both canonical
  mutable std::vector<Refused> refused_;
  mutable std::string write_refusal_;
};

}  // namespace glint::tools
