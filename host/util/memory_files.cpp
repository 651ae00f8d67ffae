// memory_files.cpp: see memory_files.h.
#include "util/memory_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace raytree {
namespace {

thread_local const MemoryFiles* current = nullptr;

std::string normal(const std::string& path) { return std::filesystem::path(path).lexically_normal().string(); }

}  // namespace

MemoryFiles::MemoryFiles(std::map<std::string, std::string> files) : previous_(current) {
  for (auto& [path, bytes] : files) files_[normal(path)] = std::move(bytes);
  current = this;
}

MemoryFiles::~MemoryFiles() { current = previous_; }

const std::string* memory_file(const std::string& path) {
  if (!current) return nullptr;
  auto it = current->files_.find(normal(path));
  return it == current->files_.end() ? nullptr : &it->second;
}

bool is_input_file(const std::string& path) { return memory_file(path) || std::filesystem::is_regular_file(path); }

std::unique_ptr<std::istream> open_input_file(const std::string& path) {
  if (const std::string* bytes = memory_file(path)) return std::make_unique<std::istringstream>(*bytes);
  return std::make_unique<std::ifstream>(path, std::ios::binary);
}

}  // namespace raytree
