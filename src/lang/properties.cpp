#include "lang/properties.h"

namespace lancer::lang {
namespace {

// Texture properties shared by every shape.
#define LANCER_TEXTURE                                                                     \
  {kSymKd, 1, 1, false}, {kSymKs, 1, 1, false}, {kSymPhong, 1, 1, false},                  \
      {kSymColor, 3, 3, false}, {kSymColour, 3, 3, false}, {kSymReflect, 1, 1, false},     \
      {kSymTransparency, 1, 1, false}, {kSymIor, 1, 1, false}, {kSymFresnel, 0, 0, false}, \
      {kSymPattern, 1, 1, false, ValueKind::kWord}, {kSymColor2, 3, 3, false},             \
      {kSymPatternScale, 1, 1, false}, {kSymImage, 1, 1, false, ValueKind::kString},       \
      {kSymMapping, 1, 1, false, ValueKind::kWord}, {                                      \
    kSymTurbulence, 1, 1, false                                                            \
  }

constexpr PropertySpec kSphere[] = {
    {kSymCenter, 3, 3, true}, {kSymRadius, 1, 1, true}, LANCER_TEXTURE};
constexpr PropertySpec kPlane[] = {
    {kSymRotation, 3, 3, false}, {kSymShift, 1, 1, true}, LANCER_TEXTURE};
constexpr PropertySpec kBox[] = {{kSymCenter, 3, 3, true},
                                 {kSymRotation, 3, 3, false},
                                 {kSymLength, 3, 3, true},
                                 LANCER_TEXTURE};
constexpr PropertySpec kLight[] = {{kSymRotation, 3, 3, false},     {kSymIntensity, 1, 3, true},
                                   {kSymPosition, 3, 3, false},     {kSymLookAt, 3, 3, false},
                                   {kSymAngle, 1, 1, false},        {kSymFalloff, 1, 1, false},
                                   {kSymFadeDistance, 1, 1, false}, {kSymFadePower, 1, 1, false},
                                   {kSymRadius, 1, 1, false},       {kSymSamples, 1, 1, false}};
constexpr PropertySpec kCamera[] = {{kSymDistance, 1, 1, false}, {kSymAngle, 1, 1, false},
                                    {kSymAperture, 1, 1, false}, {kSymPosition, 3, 3, false},
                                    {kSymLookAt, 3, 3, false},   {kSymUp, 3, 3, false}};

constexpr PropertySpec kCylinder[] = {{kSymBase, 3, 3, true},
                                      {kSymApex, 3, 3, true},
                                      {kSymRadius, 1, 1, true},
                                      {kSymOpen, 0, 0, false},
                                      LANCER_TEXTURE};
constexpr PropertySpec kCone[] = {{kSymBase, 3, 3, true},  {kSymBaseRadius, 1, 1, true},
                                  {kSymApex, 3, 3, true},  {kSymApexRadius, 1, 1, true},
                                  {kSymOpen, 0, 0, false}, LANCER_TEXTURE};
constexpr PropertySpec kDisc[] = {{kSymCenter, 3, 3, true},
                                  {kSymNormal, 3, 3, false},
                                  {kSymRadius, 1, 1, true},
                                  {kSymHole, 1, 1, false},
                                  LANCER_TEXTURE};
constexpr PropertySpec kTorus[] = {{kSymCenter, 3, 3, true},
                                   {kSymRotation, 3, 3, false},
                                   {kSymMajor, 1, 1, true},
                                   {kSymMinor, 1, 1, true},
                                   LANCER_TEXTURE};
constexpr PropertySpec kMesh[] = {
    {kSymFile, 1, 1, true, ValueKind::kString}, {kSymSmooth, 0, 0, false}, LANCER_TEXTURE};
constexpr PropertySpec kTriangle[] = {
    {kSymA, 3, 3, true}, {kSymB, 3, 3, true}, {kSymC, 3, 3, true}, LANCER_TEXTURE};

// In the order of scene::PatternKind after kNone.
constexpr const char* kPatternWords[] = {"checker", "stripes", "rings", "gradient",
                                         "noise",   "marble",  "wood"};
// In the order of scene::Mapping.
constexpr const char* kMappingWords[] = {"planar", "spherical", "cylindrical"};
#undef LANCER_TEXTURE

}  // namespace

std::span<const PropertySpec> PropertiesOf(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kSphere:
      return kSphere;
    case ObjectKind::kPlane:
      return kPlane;
    case ObjectKind::kBox:
      return kBox;
    case ObjectKind::kLight:
      return kLight;
    case ObjectKind::kCamera:
      return kCamera;
    case ObjectKind::kCylinder:
      return kCylinder;
    case ObjectKind::kCone:
      return kCone;
    case ObjectKind::kDisc:
      return kDisc;
    case ObjectKind::kTorus:
      return kTorus;
    case ObjectKind::kTriangle:
      return kTriangle;
    case ObjectKind::kMesh:
      return kMesh;
  }
  return {};
}

const PropertySpec* FindProperty(ObjectKind kind, Symbol name) {
  for (const PropertySpec& spec : PropertiesOf(kind)) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

std::span<const char* const> WordsOf(Symbol property) {
  if (property == kSymPattern) return kPatternWords;
  if (property == kSymMapping) return kMappingWords;
  return {};
}

const char* ObjectKindName(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kSphere:
      return "sphere";
    case ObjectKind::kPlane:
      return "plane";
    case ObjectKind::kBox:
      return "box";
    case ObjectKind::kLight:
      return "light";
    case ObjectKind::kCamera:
      return "camera";
    case ObjectKind::kCylinder:
      return "cylinder";
    case ObjectKind::kCone:
      return "cone";
    case ObjectKind::kDisc:
      return "disc";
    case ObjectKind::kTorus:
      return "torus";
    case ObjectKind::kTriangle:
      return "triangle";
    case ObjectKind::kMesh:
      return "mesh";
  }
  return "?";
}

}  // namespace lancer::lang
