#pragma once
// Opening a source: a name field (folder, FILE.png, FILE.oni, openni,
// freenect, synthetic:demo) with "Open", and a small file browser that lists
// the folders and .png/.oni files of a directory. Shows what is open and the
// session's latest error.
#include <filesystem>
#include <string>
#include <vector>

#include "ui/panel.h"

namespace opensf::ui {

class SourcePanel final : public Panel {
 public:
  SourcePanel();

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  struct Entry {
    std::string name;
    bool is_directory = false;
  };
  void drawOpenControls(UiContext& ctx);
  void drawInfo(const UiContext& ctx) const;
  void drawBrowser(UiContext& ctx);
  void browse(const std::filesystem::path& dir);
  void open(UiContext& ctx, const std::string& name);

  std::string name_;
  std::filesystem::path browse_dir_;
  std::vector<Entry> entries_;  // listed once per directory change, not every frame
  std::string browse_error_;
  bool show_browser_ = true;
};

}  // namespace opensf::ui
