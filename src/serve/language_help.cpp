#include "serve/language_help.h"

#include "lang/interner.h"
#include "lang/properties.h"

namespace lancer::serve {
namespace {

struct Entry {
  std::string_view name;
  std::string_view text;
};

// From docs/language.md, section 5.
constexpr Entry kPropertyMeanings[] = {
    {"center", "the centre `cx, cy, cz`"},
    {"radius", "the radius; > 0"},
    {"rotation", "rotation angles `rx, ry, rz` in radians; default `0, 0, 0`"},
    {"shift", "the distance of the plane from the origin along its normal"},
    {"length", "the edge lengths `lx, ly, lz`; each > 0"},
    {"kd", "diffuse coefficient; 0..1; default 1"},
    {"ks", "specular coefficient (Phong highlight and mirror reflection); 0..1; default 0"},
    {"phong", "Phong exponent; > 0; default 1"},
    {"color", "surface colour `r, g, b`, components in 0..255; default `255, 255, 255`"},
    {"colour", "surface colour `r, g, b`, components in 0..255; default `255, 255, 255`"},
    {"reflect", "mirror weight apart from `ks`; 0..1; default the value of `ks`"},
    {"intensity", "light intensity `i` or `r, g, b`, each in 0..1"},
    {"distance", "distance from the eye to the screen; > 0; default 1"},
    {"angle", "field of view in radians, strictly between 0 and pi; default 0.8"},
    {"aperture", "lens aperture (depth of field); >= 0; default 0"},
    {"transparency",
     "share of the light that passes through, tinted by the colour; 0..1; default 0"},
    {"ior", "index of refraction of the inside; > 0; default 1 (does not bend)"},
    {"fresnel", "a flag: the mirror weight follows the Fresnel reflectance; default off"},
    {"pattern",
     "the colour varies: `checker`, `stripes`, `rings`, `gradient`, `noise`, `marble`, `wood`"},
    {"color2", "the pattern's second colour `r, g, b`, in 0..255; default `0, 0, 0`"},
    {"pattern_scale", "size of one cell, stripe, ring or noise feature; > 0; default 1"},
    {"turbulence", "how far noise displaces `noise`, `marble` and `wood`; >= 0; default 0"},
    {"position", "where the eye or the light is: `x, y, z`; default the origin"},
    {"look_at", "the point at the centre of the image: `x, y, z`; default position + (0, 0, 1)"},
    {"up", "which way is up: `x, y, z`; default `0, 1, 0`"},
    {"fade_distance", "distance scale of the light's fading; > 0"},
    {"fade_power", "exponent of the light's fading with distance; > 0"},
    {"falloff", "a spot light's outer cone, in (0, π), at least `angle`; default π/4"},
    {"samples", "an area light's samples, a whole number in 1..1024; default 16"},
    {"light.angle", "a spot light's inner cone, in [0, π); default π/6"},
    {"light.radius", "an area light's radius (soft shadows); >= 0"},
    {"light.look_at", "the point a spot light points at: `x, y, z`"},
    {"base", "the centre of the base `x, y, z`; differs from `apex`"},
    {"apex", "the centre of the other end `x, y, z`; differs from `base`"},
    {"open", "a flag: no caps (the shape is then not a solid); default capped"},
    {"base_radius", "the radius at `base`; >= 0 (one of the radii > 0)"},
    {"apex_radius", "the radius at `apex`; >= 0, 0 for a pointed cone"},
    {"normal", "the direction the disc faces `x, y, z`; not the zero vector; default `0, 1, 0`"},
    {"hole", "the radius of the hole in the middle; 0 <= hole < radius; default 0"},
    {"major", "the radius of the ring's centre line, in its x–z plane; > 0"},
    {"minor", "the radius of the tube; > 0"},
    {"a", "the first corner `x, y, z`"},
    {"b", "the second corner `x, y, z`"},
    {"c", "the third corner `x, y, z` (not on the line through the other two)"},
    {"torus.rotation", "turns the torus from the x–z plane: `rx, ry, rz` radians; default 0"},
    {"file", "the OBJ file of a mesh, a string relative to the scene file; read once"},
    {"smooth", "a flag: shade a mesh with its vertex normals (the file's, else computed)"},
};

constexpr Entry kFunctions[] = {
    {"sin", "sin(x: flottant) -> flottant — radians"},
    {"cos", "cos(x: flottant) -> flottant — radians"},
    {"tan", "tan(x: flottant) -> flottant — radians"},
    {"asin", "asin(x: flottant) -> flottant — x in -1..1"},
    {"acos", "acos(x: flottant) -> flottant — x in -1..1"},
    {"atan", "atan(x: flottant) -> flottant"},
    {"atan2", "atan2(y: flottant, x: flottant) -> flottant"},
    {"sqrt", "sqrt(x: flottant) -> flottant — x >= 0"},
    {"exp", "exp(x: flottant) -> flottant"},
    {"log", "log(x: flottant) -> flottant — x > 0"},
    {"pow", "pow(x: flottant, y: flottant) -> flottant — the result must be finite"},
    {"abs", "abs(x) -> the type of x"},
    {"min", "min(a, b) -> entier if both are, else flottant"},
    {"max", "max(a, b) -> entier if both are, else flottant"},
    {"floor", "floor(x: flottant) -> entier"},
    {"ceil", "ceil(x: flottant) -> entier"},
    {"round", "round(x: flottant) -> entier — halves away from zero"},
    {"dot", "dot(a: vecteur, b: vecteur) -> flottant"},
    {"cross", "cross(a: vecteur, b: vecteur) -> vecteur — the cross product"},
    {"length", "length(v: vecteur) -> flottant — Euclidean length"},
    {"normalize", "normalize(v: vecteur) -> vecteur — v / length(v); not the zero vector"},
    {"random", "random(seed) -> flottant — in [0, 1), a function of the seed's value only"},
    {"noise", "noise(x, y, z) -> flottant — Perlin's gradient noise, in -1..1"},
};

constexpr Entry kKeywords[] = {
    {"ambient", "`ambient I` or `ambient r, g, b`: the ambient light, in 0..1 (top level only)"},
    {"camera", "`camera distance d angle a [aperture k] end`: the camera (top level only)"},
    {"proc", "`proc name(type name, …) statements end`: defines a procedure"},
    {"end", "closes a procedure, an `if`, a block or a transformation"},
    {"let", "`let name = expression`: binds a name to the end of the enclosing block"},
    {"put", "`put object`: places an object (a shape or a light) in the scene"},
    {"if", "`if condition then … [else …] end`: the condition is a booleen"},
    {"then", "starts the branch of an `if` taken when its condition holds"},
    {"else", "starts the branch of an `if` taken when its condition fails"},
    {"sphere", "`sphere center cx, cy, cz radius r [texture] end`"},
    {"plane", "`plane [rotation rx, ry, rz] shift s [texture] end`"},
    {"box", "`box center cx, cy, cz [rotation rx, ry, rz] length lx, ly, lz [texture] end`"},
    {"light", "`light [rotation rx, ry, rz] intensity i end`: a directional light"},
    {"translate", "`translate object by dx, dy, dz end`: a moved copy of the object"},
    {"rotate", "`rotate object by rx, ry, rz end`: a turned copy (radians)"},
    {"scale", "`scale object by s end` or `by sx, sy, sz end`: a scaled copy"},
    {"by", "separates a transformation's object from its amounts"},
    {"and", "logical and (also `&&`): the right operand is evaluated only when it decides"},
    {"or", "logical or (also `||`): the right operand is evaluated only when it decides"},
    {"not", "logical negation (also `!`)"},
    {"true", "the booleen true"},
    {"false", "the booleen false"},
    {"pi", "the constant π (flottant)"},
    {"for", "`for i = A to B [step S] [do] … end`: runs the body for i = A, A + S, … up to B"},
    {"func", "`func name(type name, …) : type statements end`: defines a function with a value"},
    {"return", "`return expression`: ends a function with its value"},
    {"include", "`include \"file.scn\"`: reads another scene file here (top level only)"},
    {"cylinder", "`cylinder base x, y, z apex x, y, z radius r [open] [texture] end`"},
    {"cone", "`cone base x, y, z base_radius r1 apex x, y, z apex_radius r2 [open] [texture] end`"},
    {"disc", "`disc center x, y, z [normal x, y, z] radius r [hole h] [texture] end`"},
    {"torus",
     "`torus center x, y, z [rotation rx, ry, rz] major R minor r [texture] end`: in its x–z "
     "plane"},
    {"triangle", "`triangle a x, y, z b x, y, z c x, y, z [texture] end`"},
    {"union", "`union a, b, … end`: one object made of several, each keeping its texture"},
    {"intersection", "`intersection a, b, … end`: the points inside all the solids"},
    {"difference",
     "`difference a, b, … end`: the points inside the solid a and outside the others"},
    {"mesh", "`mesh file \"model.obj\" [smooth] [texture] end`: a triangle mesh from an OBJ file"},
};

std::string_view Find(const Entry* begin, const Entry* end, std::string_view name) {
  for (const Entry* entry = begin; entry != end; ++entry) {
    if (entry->name == name) return entry->text;
  }
  return {};
}

const lang::Interner& WellKnownNames() {
  static const lang::Interner interner;
  return interner;
}

}  // namespace

std::vector<PropertyHelp> PropertiesHelp(lang::ObjectKind kind) {
  std::vector<PropertyHelp> help;
  const char* block = lang::ObjectKindName(kind);
  for (const lang::PropertySpec& spec : lang::PropertiesOf(kind)) {
    PropertyHelp entry;
    entry.name = std::string(WellKnownNames().Name(spec.name));
    std::string count = std::to_string(spec.min_values);
    if (spec.max_values != spec.min_values) count += " or " + std::to_string(spec.max_values);
    count += spec.max_values == 1 ? " value" : " values";
    if (spec.max_values == 0) count = "a flag, no value";
    if (spec.kind == lang::ValueKind::kWord) count = "a word";
    entry.detail =
        std::string(block) + " property: " + count + (spec.required ? ", required" : ", optional");
    // A meaning particular to the block ("light.angle") before the general one.
    std::string_view meaning = Find(std::begin(kPropertyMeanings), std::end(kPropertyMeanings),
                                    std::string(block) + "." + entry.name);
    if (meaning.empty())
      meaning = Find(std::begin(kPropertyMeanings), std::end(kPropertyMeanings), entry.name);
    entry.documentation = std::string(meaning);
    help.push_back(std::move(entry));
  }
  return help;
}

std::string PropertyHover(lang::ObjectKind kind, std::string_view name) {
  for (const PropertyHelp& property : PropertiesHelp(kind)) {
    if (property.name == name)
      return "**" + property.name + "** — " + property.detail + "\n\n" + property.documentation;
  }
  return {};
}

std::string FunctionSignature(std::string_view name) {
  const std::string_view text = Find(std::begin(kFunctions), std::end(kFunctions), name);
  return std::string(text.substr(0, text.find(" — ")));
}

std::string FunctionHover(std::string_view name) {
  const std::string_view text = Find(std::begin(kFunctions), std::end(kFunctions), name);
  if (text.empty()) return {};
  const std::size_t dash = text.find(" — ");
  std::string hover =
      "```lancer\n" + std::string(text.substr(0, dash)) + "\n```\nbuilt-in function";
  if (dash != std::string_view::npos) hover += ": " + std::string(text.substr(dash + 5));
  return hover;
}

std::string KeywordHover(std::string_view keyword) {
  return std::string(Find(std::begin(kKeywords), std::end(kKeywords), keyword));
}

const std::vector<std::string_view>& Keywords() {
  static const std::vector<std::string_view> keywords = [] {
    std::vector<std::string_view> names;
    for (const Entry& entry : kKeywords) names.push_back(entry.name);
    return names;
  }();
  return keywords;
}

const std::vector<std::string_view>& FunctionNames() {
  static const std::vector<std::string_view> functions = [] {
    std::vector<std::string_view> names;
    for (const Entry& entry : kFunctions) names.push_back(entry.name);
    return names;
  }();
  return functions;
}

}  // namespace lancer::serve
