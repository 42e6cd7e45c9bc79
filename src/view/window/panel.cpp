// The overlay and the switches panel: frame figures, the compare view's controls, and one widget
// per setting of the registry (scene/settings.h), a change of which rebuilds and re-renders.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "backends/table.h"
#include "scene/settings.h"
#include "view/window/state.h"

namespace tt::view {

static uint64_t rays(const RenderStats& s) {
  return s.primaryRays + s.shadowRays + s.reflectionRays;
}

static void drawFigures(const WindowState& s) {
  const Frame& f = *s.frame;
  const double mrays =
      f.statsA.seconds > 0 ? double(rays(f.statsA)) / f.statsA.seconds * 1e-6 : 0.0;
  ImGui::Text("%.1f fps  %.2f ms/frame  %.2f Mrays/s", s.fps, f.msA(), mrays);
  ImGui::TextWrapped(
      "rays: primary %llu, shadow %llu, reflection %llu", (unsigned long long)f.statsA.primaryRays,
      (unsigned long long)f.statsA.shadowRays, (unsigned long long)f.statsA.reflectionRays);
  const TimeSplit t = timeSplit(f.statsA);
  ImGui::TextWrapped(
      "CPU time: primary %.0f%%, shadow %.0f%%, reflection %.0f%%, shading+rest %.0f%%", t.primary,
      t.shadow, t.reflection, t.rest);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "batched traversal calls; rays traced one by one (shadow caching, sub-sampling,\n"
        "deeper reflections) count in shading+rest");
  const std::vector<float> ms(s.frameMs.begin(), s.frameMs.end());
  const float top = ms.empty() ? 1.0f : *std::max_element(ms.begin(), ms.end()) * 1.2f;
  ImGui::PlotLines("ms", ms.data(), int(ms.size()), 0, nullptr, 0.0f, top, ImVec2(0, 50));
}

static void drawCompare(WindowState& s) {
  const Frame& f = *s.frame;
  if (!f.model->b) return;
  ImGui::Separator();
  const ModelSpec& spec = s.loop.spec();
  const std::string a = sideLabel(*f.model, f.model->a->backend().name(), spec.preset);
  const std::string b =
      sideLabel(*f.model, f.model->b->backend().name(),
                spec.comparePreset.empty() ? spec.preset : spec.preset + "+" + spec.comparePreset);
  for (ViewMode m : {ViewMode::A, ViewMode::B, ViewMode::Split, ViewMode::Flicker, ViewMode::Diff,
                     ViewMode::Flip}) {
    if (m != ViewMode::A && m != ViewMode::Flicker) ImGui::SameLine();  // two rows of three
    if (ImGui::RadioButton(viewModeName(m), s.compose.mode == m)) s.compose.mode = m;
  }
  if (s.compose.mode == ViewMode::Split)
    ImGui::SliderFloat("divider", &s.compose.divider, 0.0f, 1.0f);
  if (s.compose.mode == ViewMode::Diff)
    ImGui::SliderFloat("gain", &s.compose.gain, 1.0f, 256.0f, "%.0f");
  const double total = double(f.a.width()) * f.a.height();
  ImGui::Text("differing pixels: %llu (%.3f%%)", (unsigned long long)s.differing,
              100.0 * double(s.differing) / total);
  // Each side named with what it runs: "A thesis (config switches): 972.95 ms | B embree ...".
  ImGui::TextWrapped("A %s: %.2f ms | B %s: %.2f ms", a.c_str(), f.msA(), b.c_str(), f.msB());
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "each side's own switches, as named above: a config file's thesis switches\n"
        "can make A far slower than B's backend at the same image");
}

static void drawError(const WindowState& s) {
  if (s.loop.error().empty()) return;
  ImGui::Separator();
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.4f, 1.0f));
  ImGui::TextWrapped("%s (showing the last good frame)", s.loop.error().c_str());
  ImGui::PopStyleColor();
}

static std::string label(const Setting& k) {
  if (k.kind == SettingKind::Lossless) return k.key + " [lossless]";
  if (k.kind == SettingKind::Lossy) return k.key + " [lossy]";
  return k.key;
}

static void tooltip(const Setting& k) {
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s\n%s", k.help.c_str(), describeValues(k).c_str());
}

// One widget for a setting; returns true with the new value when the user changed it.
static bool settingWidget(const Setting& k, const std::string& current, std::string& value) {
  static std::map<std::string, std::pair<std::string, std::vector<char>>>
      texts;  // synced value, edit
  const std::string name = label(k);
  switch (k.type) {
    case SettingType::Bool: {
      bool on = current == "1";
      if (!ImGui::Checkbox(name.c_str(), &on)) return false;
      value = std::to_string(int(on));
      return true;
    }
    case SettingType::Int: {
      int v = std::stoi(current);
      if (!ImGui::InputInt(name.c_str(), &v, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue))
        return false;
      value = std::to_string(std::clamp(v, int(k.lo), int(k.hi)));  // past the limits: clamped
      return true;
    }
    case SettingType::Choice: {
      if (!ImGui::BeginCombo(name.c_str(), current.c_str())) return false;
      bool changed = false;
      for (const std::string& c : k.choices)
        if (ImGui::Selectable(c.c_str(), c == current) && c != current) value = c, changed = true;
      ImGui::EndCombo();
      return changed;
    }
    default: {  // Float, List, Text: typed, applied on Enter
      auto& [synced, buf] = texts[k.key];
      if (buf.empty() || synced != current) {
        synced = current;
        buf.assign(current.begin(), current.end());
        buf.resize(256, '\0');
      }
      if (!ImGui::InputText(name.c_str(), buf.data(), buf.size(),
                            ImGuiInputTextFlags_EnterReturnsTrue))
        return false;
      value = buf.data();
      return true;
    }
  }
}

static void settingRow(WindowState& s, const Setting& k) {
  const Config& c = s.loop.model()->config;
  std::string current = c.str(k.key);
  if (current.empty() && k.key == "backend.name")
    current = defaultBackend().name;  // none named: the default
  std::string value;
  if (settingWidget(k, current, value) && s.loop.setOverride(k.key, value)) s.loop.request();
  tooltip(k);
}

// A config file keeps its own (thesis) switches; the fastest lossless set is one click away.
static void drawFastestLossless(WindowState& s) {
  if (!s.loop.model()->fromConfig || !s.loop.spec().preset.empty()) return;
  const double fast = s.loop.fastestLosslessMs();
  if (std::isnan(fast))
    ImGui::TextWrapped(
        "The config file's own switches. Measuring the fastest lossless set (preset fast, the "
        "same image as preset none)...");
  else
    ImGui::TextWrapped(
        "The config file's own switches: %.2f ms. The fastest lossless set (preset fast, the "
        "same image as preset none): %.2f ms.",
        s.frame->msA(), fast);
  if (ImGui::Button("use preset fast") && s.loop.setPreset("fast")) s.loop.request();
}

static void drawPresets(WindowState& s) {
  drawFastestLossless(s);
  const std::string& current = s.loop.spec().preset;
  if (!ImGui::BeginCombo("preset", current.empty() ? "(none)" : current.c_str())) return;
  std::vector<std::string> names = presetNames();
  names.insert(names.begin(), "");
  for (const std::string& n : names) {
    const bool picked = ImGui::Selectable(n.empty() ? "(none)" : n.c_str(), n == current);
    if (picked && n != current && s.loop.setPreset(n)) s.loop.request();
  }
  ImGui::EndCombo();
}

static void drawSettings(WindowState& s) {
  ImGui::Separator();
  drawPresets(s);
  settingRow(s, *findSetting("backend.name"));
  ImGui::Text("show:");
  settingRow(s, *findSetting("projectionextents.show"));
  settingRow(s, *findSetting("sampling.show"));
  if (!ImGui::CollapsingHeader("every switch")) return;
  for (const Setting& k : settingsRegistry()) {
    if (k.kind == SettingKind::Thesis) continue;
    ImGui::PushID(k.key.c_str());
    settingRow(s, k);
    ImGui::PopID();
  }
}

// The panel docks at the window's right edge, beside the image, never over it; Tab hides it.
void drawPanel(WindowState& s) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  if (!s.panelOpen) {
    ImGui::GetForegroundDrawList()->AddText(ImVec2(size.x - 90 * ImGui::GetIO().FontGlobalScale, 4),
                                            IM_COL32(200, 200, 200, 160), "Tab: panel");
    return;
  }
  const float w = std::min(float(s.panelW), size.x);
  ImGui::SetNextWindowPos(ImVec2(size.x - w, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, size.y), ImGuiCond_Always);
  ImGui::Begin("twintrace", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar);
  drawFigures(s);
  drawCompare(s);
  drawError(s);
  drawSettings(s);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped(
      "WASD/arrows fly, QE down/up, drag orbit, wheel dolly, R reset, C camera, "
      "Space screenshot, V view, F fullscreen, Tab panel, Esc quit");
  ImGui::PopStyleColor();
  ImGui::End();
}

}  // namespace tt::view
