// dlib imglab XML landmark files, parsed with pugixml.
#include <pugixml.hpp>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace {
std::size_t LineOfOffset(std::string_view text, std::ptrdiff_t offset) {
  if (offset < 0) return 0;
  std::size_t line = 1;
  const auto end = std::min(static_cast<std::size_t>(offset), text.size());
  for (std::size_t i = 0; i < end; ++i) line += text[i] == '\n';
  return line;
}

double Attribute(const pugi::xml_node& node, const char* name, std::string_view text, const std::string& where) {
  const Location at{where, LineOfOffset(text, node.offset_debug())};
  const pugi::xml_attribute attr = node.attribute(name);
  if (!attr) Fail(at, std::string("expected attribute ") + name + " on <" + node.name() + ">, found none");
  return ParseDouble(attr.value(), at, std::string("a number in ") + name + "=");
}
}  // namespace

LandmarkFile ParseImglabXml(std::string_view text, const std::string& where) {
  pugi::xml_document doc;
  const pugi::xml_parse_result result = doc.load_buffer(text.data(), text.size());
  if (!result) {
    Fail({where, LineOfOffset(text, result.offset)}, std::string("expected well-formed XML: ") + result.description());
  }
  const pugi::xml_node dataset = doc.child("dataset");
  if (!dataset) throw InputError(where, "expected an imglab <dataset> element, found <" + std::string(doc.first_child().name()) + ">");
  LandmarkFile file{LandmarkFormat::kImglabXml, {}, 0, {}};
  for (const pugi::xml_node image : dataset.child("images").children("image")) {
    const std::string image_file = image.attribute("file").value();
    int box_index = 0;
    for (const pugi::xml_node box : image.children("box")) {
      ++box_index;
      const Location box_at{where, LineOfOffset(text, box.offset_debug())};
      LandmarkSet set;
      set.points.resize(2, kNumIbugPoints);
      std::vector<bool> seen(kNumIbugPoints, false);
      int parts = 0;
      for (const pugi::xml_node part : box.children("part")) {
        const Location at{where, LineOfOffset(text, part.offset_debug())};
        const long long k = ParseInteger(part.attribute("name").value(), at, "a part name from 00 to 67");
        if (k < 0 || k >= kNumIbugPoints) Fail(at, "expected a part name from 00 to 67, found " + Quote(part.attribute("name").value()));
        if (seen[static_cast<std::size_t>(k)]) Fail(at, "part " + std::to_string(k) + " given twice in one box");
        seen[static_cast<std::size_t>(k)] = true;
        set.points(0, k) = Attribute(part, "x", text, where);
        set.points(1, k) = Attribute(part, "y", text, where);
        ++parts;
      }
      if (parts == 0) {
        ++file.skipped;  // a face box without landmarks
        continue;
      }
      if (parts != kNumIbugPoints) Fail(box_at, "expected 68 parts in the box, found " + std::to_string(parts));
      set.box = FaceBox{Attribute(box, "left", text, where), Attribute(box, "top", text, where), Attribute(box, "width", text, where),
                        Attribute(box, "height", text, where), std::nullopt};
      set.image = image_file;
      set.source = where + ":" + std::to_string(box_at.line) + " (" + image_file + ", box " + std::to_string(box_index) + ")";
      file.sets.push_back(std::move(set));
    }
  }
  return file;
}

}  // namespace fapbayes
