#include "import_files.hpp"

#include <algorithm>
#include <cstring>
#include <system_error>

#include "printable.hpp"

namespace glint::tools {

ImportFiles::ImportFiles(const std::optional<std::filesystem::path>& model) {
  if (!model) return;
  std::error_code ec;
  // The folder of the path as given (assimp resolves references against
  // it), with its own links resolved; the model by its target.
  const std::filesystem::path absolute = std::filesystem::absolute(*model, ec);
  if (ec) return;
  auto folder = std::filesystem::canonical(absolute.parent_path(), ec);
  if (!ec) folder_ = std::move(folder);
  auto file = std::filesystem::canonical(absolute, ec);
  if (!ec) model_ = std::move(file);
}

bool ImportFiles::allowed(const char* file) const {
  if (!file || !*file) return false;
  std::error_code ec;
  const std::filesystem::path path(file);
  const auto status = std::filesystem::status(path, ec);  // (follows links)
  if (ec || !std::filesystem::exists(status)) return false;
  const std::string name = path.filename().string();
  const auto refuse = [&](const std::string& why) {
    refused_.push_back({name, "it refers to '" + printable(std::string(file)) + "', which " + why});
    return false;
  };
  if (!folder_) return refuse("a model read from memory may not open");
  if (!std::filesystem::is_regular_file(status)) return refuse("is not a regular file");
  const std::filesystem::path target = std::filesystem::canonical(path, ec);
  if (ec) return refuse("cannot be resolved");
  if (!(model_ && target == *model_)) {
    const auto [f, t] = std::mismatch(folder_->begin(), folder_->end(), target.begin(), target.end());
    if (f != folder_->end()) return refuse("lies outside the model's folder (after symbolic links resolve)");
  }
  // Found: an earlier probe of the same name elsewhere was not the file.
  std::erase_if(refused_, [&](const Refused& r) { return r.name == name; });
  return true;
}

std::string ImportFiles::refusal() const {
  if (!write_refusal_.empty()) return write_refusal_;
  return refused_.empty() ? std::string() : refused_.front().why;
}

bool ImportFiles::Exists(const char* file) const { return allowed(file); }

Assimp::IOStream* ImportFiles::Open(const char* file, const char* mode) {
  // Reading only (no reader writes; a mode with 'w', 'a' or '+' is refused).
  if (!mode || std::strpbrk(mode, "wa+")) {
    if (write_refusal_.empty()) write_refusal_ = "the importer asked to write '" + printable(file ? std::string(file) : "") + "'";
    return nullptr;
  }
  return allowed(file) ? Assimp::DefaultIOSystem::Open(file, mode) : nullptr;
}

}  // namespace glint::tools
