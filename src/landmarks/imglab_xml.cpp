// dlib imglab XML landmark files, parsed with pugixml.
#include <pugixml.hpp>

#include <algorithm>
#include <vector>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace {
// The line of a byte offset, by binary search over the newlines found once (a
// count from the start for every node made large files quadratic).
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') newlines_.push_back(i);
    }
  }
  std::size_t operator()(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return 1 + static_cast<std::size_t>(std::lower_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset)) - newlines_.begin());
  }

 private:
  std::vector<std::size_t> newlines_;
};

double Attribute(const pugi::xml_node& node, const char* name, const LineIndex& line_of, const std::string& where) {
  const Location at{where, line_of(node.offset_debug())};
  const pugi::xml_attribute attr = node.attribute(name);
  if (!attr) Fail(at, std::string("expected attribute ") + name + " on <" + node.name() + ">, found none");
  return ParseDouble(attr.value(), at, std::string("a number in ") + name + "=");
}
}  // namespace

LandmarkFile ParseImglabXml(std::string_view text, const std::string& where) {
  const LineIndex line_of(text);
  pugi::xml_document doc;
  const pugi::xml_parse_result result = doc.load_buffer(text.data(), text.size());
  if (!result) {
    Fail({where, line_of(result.offset)}, std::string("expected well-formed XML: ") + result.description());
  }
  const pugi::xml_node dataset = doc.child("dataset");
  if (!dataset) throw InputError(where, "expected an imglab <dataset> element, found <" + std::string(doc.first_child().name()) + ">");
  LandmarkFile file{LandmarkFormat::kImglabXml, {}, 0, {}};
  for (const pugi::xml_node image : dataset.child("images").children("image")) {
    const std::string image_file = image.attribute("file").value();
    int box_index = 0;
    for (const pugi::xml_node box : image.children("box")) {
      ++box_index;
      const Location box_at{where, line_of(box.offset_debug())};
      LandmarkSet set;
      set.points.resize(2, kNumIbugPoints);
      std::vector<bool> seen(kNumIbugPoints, false);
      int parts = 0;
      for (const pugi::xml_node part : box.children("part")) {
        const Location at{where, line_of(part.offset_debug())};
        const long long k = ParseInteger(part.attribute("name").value(), at, "a part name from 00 to 67");
        if (k < 0 || k >= kNumIbugPoints) Fail(at, "expected a part name from 00 to 67, found " + Quote(part.attribute("name").value()));
        if (seen[static_cast<std::size_t>(k)]) Fail(at, "part " + std::to_string(k) + " given twice in one box");
        seen[static_cast<std::size_t>(k)] = true;
        set.points(0, k) = Attribute(part, "x", line_of, where);
        set.points(1, k) = Attribute(part, "y", line_of, where);
        ++parts;
      }
      if (parts == 0) {
        ++file.skipped;  // a face box without landmarks
        continue;
      }
      if (parts != kNumIbugPoints) Fail(box_at, "expected 68 parts in the box, found " + std::to_string(parts));
      set.box = FaceBox{Attribute(box, "left", line_of, where), Attribute(box, "top", line_of, where), Attribute(box, "width", line_of, where),
                        Attribute(box, "height", line_of, where), std::nullopt};
      set.image = image_file;
      set.source = where + ":" + std::to_string(box_at.line) + " (" + image_file + ", box " + std::to_string(box_index) + ")";
      file.sets.push_back(std::move(set));
    }
  }
  return file;
}

}  // namespace fapbayes
