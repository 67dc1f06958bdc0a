#pragma once

#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "lang/token.h"

namespace lancer::lang {

// Names the language knows; interned first so that their symbols are these constants.
enum WellKnown : Symbol {
  // Properties.
  kSymCenter,
  kSymRadius,
  kSymRotation,
  kSymShift,
  kSymLength,
  kSymKd,
  kSymKs,
  kSymPhong,
  kSymColor,
  kSymColour,
  kSymReflect,
  kSymIntensity,
  kSymDistance,
  kSymAngle,
  kSymAperture,
  kSymPosition,
  kSymLookAt,
  kSymUp,
  kSymFalloff,
  kSymFadeDistance,
  kSymFadePower,
  kSymSamples,
  kSymTransparency,
  kSymIor,
  kSymFresnel,
  kSymPattern,
  kSymColor2,
  kSymPatternScale,
  kSymTurbulence,
  kSymImage,
  kSymMapping,
  kSymBase,
  kSymApex,
  kSymOpen,
  kSymBaseRadius,
  kSymApexRadius,
  kSymNormal,
  kSymHole,
  kSymMajor,
  kSymMinor,
  kSymA,
  kSymB,
  kSymC,
  kSymFile,
  kSymSmooth,
  kSymBackground,  // the global statement (not a reserved word)
  // Type names (French and English).
  kSymObjet,
  kSymObject,
  kSymFlottant,
  kSymFloat,
  kSymEntier,
  kSymInt,
  kSymBooleen,
  kSymBool,
  kSymChaine,
  kSymString,
  kSymVecteur,
  kSymVector,
  // Built-in functions.
  kSymSin,
  kSymCos,
  kSymTan,
  kSymAsin,
  kSymAcos,
  kSymAtan,
  kSymAtan2,
  kSymSqrt,
  kSymAbs,
  kSymMin,
  kSymMax,
  kSymFloor,
  kSymCeil,
  kSymRound,
  kSymPow,
  kSymExp,
  kSymLog,
  kSymDot,
  kSymCross,
  kSymNormalize,
  kSymRandom,
  kSymNoise,
  // Words with a meaning in one place only, not reserved: 'for i = 1 to n step 2 do'.
  kSymTo,
  kSymStep,
  kSymDo,
  kWellKnownCount
};
// Built-in functions are [kFirstFunction, kEndFunctions), and 'length' (also a property).
inline constexpr Symbol kEndFunctions = kSymTo;
inline constexpr Symbol kFirstFunction = kSymSin;
inline constexpr Symbol kFirstType = kSymObjet;
inline constexpr Symbol kFirstProperty = kSymCenter;

// Maps identifier text to small integers and back. Names are copied: the interner outlives
// the source text.
class Interner {
 public:
  Interner();
  Symbol Intern(std::string_view text);
  std::string_view Name(Symbol symbol) const { return names_[symbol]; }
  std::size_t size() const { return names_.size(); }

 private:
  void Grow();

  std::deque<std::string> storage_;
  std::vector<std::string_view> names_;
  std::vector<std::uint64_t> hashes_;  // of each symbol's name
  // Open addressing over symbols (kEmpty = free), at most half full.
  std::vector<Symbol> table_;
};

}  // namespace lancer::lang
