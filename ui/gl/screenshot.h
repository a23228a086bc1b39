#pragma once
#include <filesystem>

namespace opensf::ui {

// Saves the default framebuffer (what was just drawn, before the swap) as a
// PNG. Throws opensf::Error naming the file when it cannot be written.
void saveWindowScreenshot(const std::filesystem::path& file, int width, int height);

}  // namespace opensf::ui
