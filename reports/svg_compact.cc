// Rewrites PLplot's SVG as the same picture in fewer bytes (reports/svg_compact.h): a
// small element tree is read, simplified and written out again.
#include "reports/svg_compact.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "src/error.h"

namespace cablefit {

namespace {

struct Node {
  std::string name;  // empty for a text node
  std::vector<std::pair<std::string, std::string>> attributes;  // values as written
  std::vector<Node> children;
  std::string text;  // a text node's characters, references as written

  const std::string* Attribute(std::string_view key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return &v;
    return nullptr;
  }
  void Erase(std::string_view key, std::string_view only_if_value) {
    for (size_t i = 0; i < attributes.size(); ++i)
      if (attributes[i].first == key && attributes[i].second == only_if_value) {
        attributes.erase(attributes.begin() + static_cast<long>(i));
        return;
      }
  }
};

bool IsSpace(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }
bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '_' || c == '.';
}

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}

  Node Document() {
    SkipProlog();
    if (at_ >= s_.size() || s_[at_] != '<') Fail("no root element");
    Node root = Element();
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw IoError("cannot read the figure's SVG at byte " + std::to_string(at_) + ": " + what);
  }

  bool StartsWith(std::string_view p) const { return s_.compare(at_, p.size(), p) == 0; }

  void SkipPast(std::string_view end) {
    const size_t found = s_.find(end, at_);
    if (found == std::string::npos) Fail("unterminated '" + std::string(end) + "'");
    at_ = found + end.size();
  }

  void SkipProlog() {
    while (true) {
      while (at_ < s_.size() && IsSpace(s_[at_])) ++at_;
      if (StartsWith("<?")) SkipPast("?>");
      else if (StartsWith("<!--")) SkipPast("-->");
      else if (StartsWith("<!")) Fail("a DTD or CDATA section");
      else return;
    }
  }

  std::string Name() {
    const size_t start = at_;
    while (at_ < s_.size() && IsNameChar(s_[at_])) ++at_;
    if (at_ == start) Fail("expected a name");
    return s_.substr(start, at_ - start);
  }

  // at_ is at '<' of a start tag.
  Node Element() {
    ++at_;
    Node node;
    node.name = Name();
    while (true) {
      while (at_ < s_.size() && IsSpace(s_[at_])) ++at_;
      if (at_ >= s_.size()) Fail("unterminated <" + node.name + ">");
      if (StartsWith("/>")) {
        at_ += 2;
        return node;
      }
      if (s_[at_] == '>') {
        ++at_;
        break;
      }
      std::string key = Name();
      while (at_ < s_.size() && IsSpace(s_[at_])) ++at_;
      if (at_ >= s_.size() || s_[at_] != '=') Fail("attribute '" + key + "' has no value");
      ++at_;
      while (at_ < s_.size() && IsSpace(s_[at_])) ++at_;
      if (at_ >= s_.size() || (s_[at_] != '"' && s_[at_] != '\'')) Fail("attribute '" + key + "' is not quoted");
      const char quote = s_[at_++];
      const size_t end = s_.find(quote, at_);
      if (end == std::string::npos) Fail("unterminated value of '" + key + "'");
      node.attributes.emplace_back(std::move(key), s_.substr(at_, end - at_));
      at_ = end + 1;
    }
    while (true) {
      if (at_ >= s_.size()) Fail("<" + node.name + "> is not closed");
      if (StartsWith("</")) {
        at_ += 2;
        if (Name() != node.name) Fail("</...> does not close <" + node.name + ">");
        while (at_ < s_.size() && IsSpace(s_[at_])) ++at_;
        if (at_ >= s_.size() || s_[at_] != '>') Fail("malformed end tag of <" + node.name + ">");
        ++at_;
        return node;
      }
      if (StartsWith("<!--")) {
        SkipPast("-->");
      } else if (StartsWith("<!") || StartsWith("<?")) {
        Fail("a declaration inside <" + node.name + ">");
      } else if (s_[at_] == '<') {
        node.children.push_back(Element());
      } else {
        const size_t end = s_.find('<', at_);
        if (end == std::string::npos) Fail("<" + node.name + "> is not closed");
        Node text;
        text.text = s_.substr(at_, end - at_);
        node.children.push_back(std::move(text));
        at_ = end;
      }
    }
  }

  const std::string& s_;
  size_t at_ = 0;
};

// "12.3400" -> "12.34", "-0.00" -> "0", "1.000000e+00" -> "1": at most `decimals` decimals.
std::string ShortNumber(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string out = buffer;
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out;
}

// Every number in a value of numbers and separators, rewritten by ShortNumber.
std::string ShortNumbers(const std::string& value, int decimals) {
  std::string out;
  const char* p = value.c_str();
  while (*p) {
    const bool starts_number = std::isdigit(static_cast<unsigned char>(*p)) ||
                               ((*p == '-' || *p == '+' || *p == '.') && std::isdigit(static_cast<unsigned char>(p[1]))) ||
                               ((*p == '-' || *p == '+') && p[1] == '.' && std::isdigit(static_cast<unsigned char>(p[2])));
    if (!starts_number) {
      out += *p++;
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    out += ShortNumber(v, decimals);
    p = end;
  }
  return out;
}

// The attributes whose values are numbers (or lists of them) in PLplot's output.
const std::set<std::string, std::less<>> kNumericAttributes = {"stroke-width", "x", "y", "width", "height",
                                                               "transform", "font-size", "dy", "points", "viewBox"};

std::string ShortColour(const std::string& c) {
  if (c.size() == 7 && c[0] == '#' && c[1] == c[2] && c[3] == c[4] && c[5] == c[6])
    return std::string{'#', c[1], c[3], c[5]};
  return c;
}

// "&#x61;" -> "a" for printable ASCII other than < > & (and the quote, for symmetry).
std::string DecodeAsciiReferences(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    if (text.compare(i, 3, "&#x") == 0) {
      const size_t end = text.find(';', i);
      if (end != std::string::npos && end - i <= 8) {
        const long code = std::strtol(text.substr(i + 3, end - i - 3).c_str(), nullptr, 16);
        if (code >= 0x20 && code < 0x7f && code != '<' && code != '>' && code != '&' && code != '"') {
          out += static_cast<char>(code);
          i = end + 1;
          continue;
        }
      }
    }
    out += text[i++];
  }
  return out;
}

struct Tenths {
  long long x = 0, y = 0;
  bool operator==(const Tenths& o) const { return x == o.x && y == o.y; }
};

std::vector<Tenths> ParsePoints(const std::string& points) {
  std::vector<Tenths> out;
  const char* p = points.c_str();
  while (true) {
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    if (end == p) break;
    p = end;
    while (*p == ',' || IsSpace(*p)) ++p;
    const double y = std::strtod(p, &end);
    if (end == p) throw IoError("cannot read the figure's SVG: a polyline's points end in an x without its y");
    if (!(std::fabs(x) < 1e12 && std::fabs(y) < 1e12))
      throw IoError("cannot read the figure's SVG: a point is not finite or off any page");
    p = end;
    while (*p == ',' || IsSpace(*p)) ++p;
    out.push_back({std::llround(x * 10.0), std::llround(y * 10.0)});
  }
  return out;
}

std::string TenthsText(long long t) {
  std::string out = t < 0 ? "-" : "";
  const long long a = std::llabs(t);
  out += std::to_string(a / 10);
  if (a % 10 != 0) {
    out += '.';
    out += static_cast<char>('0' + a % 10);
  }
  return out;
}

// Appends "x,y" to a path's data, with a separator only where a number would run on.
void AppendPair(std::string* d, long long x, long long y) {
  const std::string xs = TenthsText(x), ys = TenthsText(y);
  const char last = d->empty() ? 'M' : d->back();
  if (std::isdigit(static_cast<unsigned char>(last)) && xs[0] != '-') *d += ' ';
  *d += xs;
  if (ys[0] != '-') *d += ',';
  *d += ys;
}

// One <path> for a run of polylines with the same attributes (the first's): unfilled ones
// joined, or one filled one alone.
Node PathFor(const std::vector<const Node*>& run) {
  Node path;
  path.name = "path";
  for (const auto& attribute : run.front()->attributes)
    if (attribute.first != "points") path.attributes.push_back(attribute);
  std::string d;
  bool have_pen = false;
  Tenths pen;
  for (const Node* polyline : run) {
    const std::string* points = polyline->Attribute("points");
    const std::vector<Tenths> p = points ? ParsePoints(*points) : std::vector<Tenths>{};
    if (p.size() < 2) continue;
    if (!(have_pen && p.front() == pen)) {
      // A subpath starts here; it is drawn only if some segment of it has a length.
      bool visible = false;
      for (size_t i = 1; i < p.size() && !visible; ++i) visible = !(p[i] == p[0]);
      if (!visible) continue;
      d += 'M';
      AppendPair(&d, p[0].x, p[0].y);
      d += 'l';
      pen = p[0];
      have_pen = true;
    }
    for (size_t i = 1; i < p.size(); ++i) {
      if (p[i] == pen) continue;
      AppendPair(&d, p[i].x - pen.x, p[i].y - pen.y);
      pen = p[i];
    }
  }
  path.attributes.emplace_back("d", d);
  return path;
}

bool SameAttributesButPoints(const Node& a, const Node& b) {
  auto without_points = [](const Node& n) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& attribute : n.attributes)
      if (attribute.first != "points") out.push_back(attribute);
    return out;
  };
  return without_points(a) == without_points(b);
}

bool Unfilled(const Node& n) {
  const std::string* fill = n.Attribute("fill");
  return fill && *fill == "none";
}

bool WhitespaceOnly(const Node& n) { return n.name.empty() && n.text.find_first_not_of(" \t\r\n") == std::string::npos; }

// The ids of clip paths that only clip to a box containing [0, width] x [0, height] (to
// within one unit): they clip nothing that is visible.
std::set<std::string> PageClipIds(const Node& node, double width, double height) {
  std::set<std::string> ids;
  std::vector<const Node*> stack = {&node};
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    for (const Node& child : n->children) stack.push_back(&child);
    if (n->name != "clipPath" || !n->Attribute("id")) continue;
    std::vector<const Node*> shapes;
    for (const Node& child : n->children)
      if (!WhitespaceOnly(child)) shapes.push_back(&child);
    if (shapes.size() != 1 || shapes[0]->name != "polygon" || !shapes[0]->Attribute("points")) continue;
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const Tenths& p : ParsePoints(*shapes[0]->Attribute("points"))) {
      lo_x = std::fmin(lo_x, p.x / 10.0), hi_x = std::fmax(hi_x, p.x / 10.0);
      lo_y = std::fmin(lo_y, p.y / 10.0), hi_y = std::fmax(hi_y, p.y / 10.0);
    }
    if (lo_x <= 1 && lo_y <= 1 && hi_x >= width - 1 && hi_y >= height - 1) ids.insert(*n->Attribute("id"));
  }
  return ids;
}

struct Simplifier {
  std::set<std::string> page_clips;
  bool moved_font_family = false;

  void Attributes(Node& n) {
    n.Erase("stroke-opacity", "1.000000");
    n.Erase("fill-opacity", "1.000000");
    if (n.name == "text") {
      n.Erase("dominant-baseline", "no-change");
      n.Erase("x", "0.000000");
      n.Erase("x", "-0.000000");
    }
    if (n.name == "tspan") {
      n.Erase("font-style", "normal");
      n.Erase("font-weight", "normal");
      const size_t before = n.attributes.size();
      n.Erase("font-family", "sans-serif");
      moved_font_family |= n.attributes.size() != before;
    }
    for (auto& [key, value] : n.attributes) {
      if (kNumericAttributes.count(key)) value = ShortNumbers(value, 2);
      if (key == "fill" || key == "stroke") value = ShortColour(value);
    }
  }

  // Simplifies n's children, in place; `in_text`: inside a <text> (keep all characters).
  void Children(Node& n, bool in_text) {
    std::vector<Node> out;
    for (size_t i = 0; i < n.children.size(); ++i) {
      Node& child = n.children[i];
      if (child.name.empty()) {
        if (in_text) {
          child.text = DecodeAsciiReferences(child.text);
          out.push_back(std::move(child));
        } else if (!WhitespaceOnly(child)) {
          out.push_back(std::move(child));
        }
        continue;
      }
      if (child.name == "clipPath" && child.Attribute("id") && page_clips.count(*child.Attribute("id"))) continue;
      if (child.name == "g" && child.attributes.size() == 1 && child.attributes[0].first == "clip-path") {
        const std::string& ref = child.attributes[0].second;  // url(#ID)
        if (ref.size() > 6 && page_clips.count(ref.substr(5, ref.size() - 6))) {
          Children(child, in_text);
          for (Node& grandchild : child.children) out.push_back(std::move(grandchild));
          continue;
        }
      }
      if (child.name == "polyline" && Unfilled(child)) {
        std::vector<const Node*> run = {&child};
        size_t j = i + 1;
        while (true) {
          size_t k = j;
          while (k < n.children.size() && WhitespaceOnly(n.children[k])) ++k;
          if (k < n.children.size() && n.children[k].name == "polyline" &&
              SameAttributesButPoints(n.children[k], child)) {
            run.push_back(&n.children[k]);
            j = k + 1;
          } else {
            break;
          }
        }
        Node path = PathFor(run);
        i = j - 1;
        if (path.Attribute("d")->empty()) continue;
        Attributes(path);
        out.push_back(std::move(path));
        continue;
      }
      if (child.name == "polyline" && child.Attribute("points")) {  // filled: a path of its own
        Node path = PathFor({&child});
        if (path.Attribute("d")->empty()) continue;
        Attributes(path);
        out.push_back(std::move(path));
        continue;
      }
      Attributes(child);
      Children(child, in_text || child.name == "text");
      out.push_back(std::move(child));
    }
    n.children = std::move(out);
  }
};

void Write(const Node& n, bool in_text, std::string* out) {
  if (n.name.empty()) {
    *out += n.text;
    return;
  }
  *out += '<';
  *out += n.name;
  for (const auto& [key, value] : n.attributes) {
    *out += ' ';
    *out += key;
    *out += "=\"";
    *out += value;
    *out += '"';
  }
  if (n.children.empty()) {
    *out += "/>";
  } else {
    *out += '>';
    const bool text = in_text || n.name == "text";
    if (!text) *out += '\n';
    for (const Node& child : n.children) Write(child, text, out);
    *out += "</";
    *out += n.name;
    *out += '>';
  }
  if (!in_text) *out += '\n';
}

double NumberOr(const std::string* value, double fallback) {
  if (!value) return fallback;
  char* end = nullptr;
  const double v = std::strtod(value->c_str(), &end);
  return end == value->c_str() ? fallback : v;
}

}  // namespace

std::string CompactSvg(const std::string& svg) {
  Node root = Reader(svg).Document();
  if (root.name != "svg") throw IoError("cannot read the figure's SVG: its root is <" + root.name + ">, not <svg>");
  // The page's size, from the viewBox (PLplot writes "0 0 W H").
  double width = NumberOr(root.Attribute("width"), 0), height = NumberOr(root.Attribute("height"), 0);
  if (const std::string* box = root.Attribute("viewBox")) {
    double x0 = 0, y0 = 0;
    if (std::sscanf(box->c_str(), "%lf %lf %lf %lf", &x0, &y0, &width, &height) != 4) width = height = 0;
  }
  Simplifier simplifier;
  if (width > 0 && height > 0) simplifier.page_clips = PageClipIds(root, width, height);
  simplifier.Attributes(root);
  simplifier.Children(root, false);
  if (simplifier.moved_font_family) root.attributes.emplace_back("style", "font-family:sans-serif");
  std::string out;
  out.reserve(svg.size() / 3);
  Write(root, false, &out);
  return out;
}

}  // namespace cablefit
