// The language server driven by a scripted client (framed JSON-RPC in, framed JSON-RPC out),
// and the pieces under it: UTF-16 positions, the symbol index.
#include <gtest/gtest.h>

#include <sstream>

#include "serve/language_help.h"
#include "serve/lsp_server.h"
#include "serve/symbols.h"
#include "serve/text_position.h"

namespace lancer::serve {
namespace {

using nlohmann::json;

TEST(LineIndex, CountsUtf16CodeUnits) {
  // "é" is 2 bytes and 1 unit, "球" 3 bytes and 1 unit, "😀" 4 bytes and 2 units.
  const std::string text = "ab\né球😀x\n";
  const LineIndex lines(text);
  EXPECT_EQ(lines.ToPosition(0), (Utf16Position{0, 0}));
  EXPECT_EQ(lines.ToPosition(3), (Utf16Position{1, 0}));
  EXPECT_EQ(lines.ToPosition(5), (Utf16Position{1, 1}));   // after é
  EXPECT_EQ(lines.ToPosition(8), (Utf16Position{1, 2}));   // after 球
  EXPECT_EQ(lines.ToPosition(12), (Utf16Position{1, 4}));  // after 😀
  EXPECT_EQ(lines.ToOffset({1, 4}), 12u);
  EXPECT_EQ(lines.ToOffset({1, 99}), 13u);  // clamps to the end of the line
  EXPECT_EQ(lines.ToOffset({7, 0}), text.size());
}

// Line by line, 0-based, as the protocol counts.
const char* const kScene =
    "let décalage = 2.5\n"                           // 0
    "proc rangée(objet o, entier n)\n"               // 1
    "  if n > 0 then\n"                              // 2
    "    put translate o by décalage, 0, 0 end\n"    // 3
    "    rangée(o, n - 1)\n"                         // 4
    "  end\n"                                        // 5
    "end\n"                                          // 6
    "let 球 = sphere center 0, 0, 0 radius 1 end\n"  // 7
    "rangée(球, 2.5)\n"                              // 8
    "put light rotation 0, 0, 0 intensity 1 end\n";  // 9

TEST(SymbolIndex, ScopesFollowTheLanguage) {
  const SymbolIndex index = SymbolIndex::Build(kScene);
  const std::string text = kScene;
  const auto offset_of = [&](const std::string& needle, std::size_t from = 0) {
    return static_cast<std::uint32_t>(text.find(needle, from));
  };
  // 'o' in the body is the parameter; 'décalage' the top-level let above the procedure.
  const Definition* o = index.Resolve("o", offset_of("o by"));
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->kind, DefinitionKind::kParameter);
  EXPECT_EQ(o->type, "objet");
  const Definition* shift = index.Resolve("décalage", offset_of("décalage,"));
  ASSERT_NE(shift, nullptr);
  EXPECT_EQ(shift->type, "flottant");
  // The procedure does not see the let written below it, nor the top level its parameters.
  EXPECT_EQ(index.Resolve("球", offset_of("o by")), nullptr);
  EXPECT_EQ(index.Resolve("n", offset_of("rangée(球")), nullptr);
  const Definition* ball = index.Resolve("球", offset_of("球, 2.5"));
  ASSERT_NE(ball, nullptr);
  EXPECT_EQ(ball->type, "objet");
  EXPECT_EQ(index.BlockAt(offset_of("radius")), lang::ObjectKind::kSphere);
  EXPECT_EQ(index.BlockAt(offset_of("rangée(球")), std::nullopt);
}

TEST(SymbolIndex, InfersTheTypeOfALet) {
  const SymbolIndex index = SymbolIndex::Build(
      "let a = 3\nlet b = a * 2\nlet c = floor(b / 2)\nlet d = b / 2\nlet e = a < 2\n"
      "let f = translate sphere center 0,0,0 radius 1 end by 1,0,0 end\n");
  std::map<std::string, std::string> types;
  for (const Definition& d : index.definitions()) types[d.name] = d.type;
  EXPECT_EQ(types["a"], "entier");
  EXPECT_EQ(types["b"], "entier");
  EXPECT_EQ(types["c"], "entier");
  EXPECT_EQ(types["d"], "flottant");
  EXPECT_EQ(types["e"], "booleen");
  EXPECT_EQ(types["f"], "objet");
}

// The new shapes are blocks (their properties complete there) and, with the CSG operations,
// objects; a CSG's 'end' closes it and not the enclosing block.
TEST(SymbolIndex, KnowsTheShapesAndCsg) {
  const std::string text =
      "let t = torus center 0,0,5 major 1 minor 0.2 end\n"
      "let d = difference cylinder base 0,0,0 apex 0,1,0 radius 1 end, t end\n"
      "let n = 2\n";
  const SymbolIndex index = SymbolIndex::Build(text);
  std::map<std::string, std::string> types;
  for (const Definition& d : index.definitions()) types[d.name] = d.type;
  EXPECT_EQ(types["t"], "objet");
  EXPECT_EQ(types["d"], "objet");
  EXPECT_EQ(types["n"], "entier");
  EXPECT_EQ(index.BlockAt(static_cast<std::uint32_t>(text.find("major"))),
            lang::ObjectKind::kTorus);
  EXPECT_EQ(index.BlockAt(static_cast<std::uint32_t>(text.find("apex"))),
            lang::ObjectKind::kCylinder);
  EXPECT_EQ(index.BlockAt(static_cast<std::uint32_t>(text.find("let n"))), std::nullopt);
  EXPECT_NE(index.Resolve("t", static_cast<std::uint32_t>(text.find("t end"))), nullptr);
  // Hovers: the keywords' syntax, the properties' meaning in their block.
  EXPECT_NE(KeywordHover("difference").find("`difference a, b, … end`"), std::string::npos);
  EXPECT_NE(KeywordHover("torus").find("major R minor r"), std::string::npos);
  EXPECT_NE(PropertyHover(lang::ObjectKind::kDisc, "hole").find("disc property: 1 value, optional"),
            std::string::npos);
}

// A scripted client: frames the requests, runs the server over them, reads back every message.
class Client {
 public:
  void Send(const json& message) {
    const std::string body = message.dump();
    input_ << "Content-Length: " << body.size() << "\r\n\r\n" << body;
  }
  void Request(int id, const std::string& method, json params) {
    Send({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
  }
  void Notify(const std::string& method, json params) {
    Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
  }
  // Runs the server over everything sent; returns its exit status.
  int Run() {
    std::istringstream in(input_.str());
    std::ostringstream out;
    LspServer server(in, out, lang::Limits{}, nullptr);
    const int status = server.Run();
    Parse(out.str());
    return status;
  }
  const json* Response(int id) const {
    for (const json& message : messages_) {
      if (message.contains("id") && message["id"] == id) return &message;
    }
    return nullptr;
  }
  std::vector<json> Diagnostics() const {
    std::vector<json> published;
    for (const json& message : messages_) {
      if (message.value("method", "") == "textDocument/publishDiagnostics")
        published.push_back(message["params"]["diagnostics"]);
    }
    return published;
  }

 private:
  void Parse(const std::string& output) {
    std::size_t at = 0;
    while ((at = output.find("Content-Length: ", at)) != std::string::npos) {
      const std::size_t length = std::stoul(output.substr(at + 16));
      const std::size_t body = output.find("\r\n\r\n", at) + 4;
      messages_.push_back(json::parse(output.substr(body, length)));
      at = body + length;
    }
  }
  std::ostringstream input_;
  std::vector<json> messages_;
};

const char* const kUri = "file:///tmp/lsp%20test/r%C3%A9p.scn";

json At(int line, int character) {
  return {{"textDocument", {{"uri", kUri}}},
          {"position", {{"line", line}, {"character", character}}}};
}

json Range(int line, int begin, int end) {
  return {{"start", {{"line", line}, {"character", begin}}},
          {"end", {{"line", line}, {"character", end}}}};
}

class LspSession : public ::testing::Test {
 protected:
  void Open(const std::string& text) {
    client_.Request(1, "initialize", {{"capabilities", json::object()}});
    client_.Notify("initialized", json::object());
    client_.Notify("textDocument/didOpen",
                   {{"textDocument",
                     {{"uri", kUri}, {"languageId", "lancer"}, {"version", 1}, {"text", text}}}});
  }
  int Finish() {
    client_.Request(999, "shutdown", nullptr);
    client_.Notify("exit", nullptr);
    return client_.Run();
  }
  Client client_;
};

TEST_F(LspSession, PublishesDiagnosticsWithNotesInUtf16) {
  Open(kScene);
  EXPECT_EQ(Finish(), 0);
  const json* initialize = client_.Response(1);
  ASSERT_NE(initialize, nullptr);
  EXPECT_EQ((*initialize)["result"]["capabilities"]["positionEncoding"], "utf-16");
  const std::vector<json> published = client_.Diagnostics();
  ASSERT_EQ(published.size(), 1u);
  ASSERT_EQ(published[0].size(), 1u);
  const json& diagnostic = published[0][0];
  // "rangée(球, " is 10 UTF-16 units (13 bytes): the argument 2.5 starts at character 10.
  EXPECT_EQ(diagnostic["range"], Range(8, 10, 13));
  EXPECT_EQ(diagnostic["severity"], 1);
  EXPECT_EQ(diagnostic["message"], "argument 2 of 'rangée' must be 'entier', found 'flottant'");
  ASSERT_EQ(diagnostic["relatedInformation"].size(), 1u);
  const json& note = diagnostic["relatedInformation"][0];
  EXPECT_EQ(note["location"]["uri"], kUri);
  // "proc rangée(objet o, entier " is 28 units.
  EXPECT_EQ(note["location"]["range"], Range(1, 28, 29));
  EXPECT_EQ(note["message"], "parameter 'n' is declared here");
}

TEST_F(LspSession, ChangesRepublishAndCloseClears) {
  Open(kScene);
  std::string fixed = kScene;
  fixed.replace(fixed.find("2.5)"), 3, "3");
  client_.Notify("textDocument/didChange", {{"textDocument", {{"uri", kUri}, {"version", 2}}},
                                            {"contentChanges", json::array({{{"text", fixed}}})}});
  client_.Notify("textDocument/didClose", {{"textDocument", {{"uri", kUri}}}});
  Finish();
  const std::vector<json> published = client_.Diagnostics();
  ASSERT_EQ(published.size(), 3u);
  EXPECT_EQ(published[0].size(), 1u);
  EXPECT_TRUE(published[1].empty());
  EXPECT_TRUE(published[2].empty());
}

TEST_F(LspSession, HoverShowsTypesSignaturesAndProperties) {
  Open(kScene);
  client_.Request(2, "textDocument/hover", At(3, 24));  // décalage
  client_.Request(3, "textDocument/hover", At(3, 18));  // o
  client_.Request(4, "textDocument/hover", At(8, 2));   // rangée
  client_.Request(5, "textDocument/hover", At(7, 32));  // radius
  client_.Request(6, "textDocument/hover", At(0, 16));  // a number: nothing to say
  Finish();
  const auto hover = [&](int id) {
    const json* response = client_.Response(id);
    if (!response || (*response)["result"].is_null()) return std::string();
    return (*response)["result"]["contents"]["value"].get<std::string>();
  };
  EXPECT_NE(hover(2).find("let décalage: flottant"), std::string::npos) << hover(2);
  EXPECT_NE(hover(3).find("objet o"), std::string::npos) << hover(3);
  EXPECT_NE(hover(3).find("parameter"), std::string::npos) << hover(3);
  EXPECT_NE(hover(4).find("proc rangée(objet o, entier n)"), std::string::npos) << hover(4);
  EXPECT_NE(hover(5).find("sphere property"), std::string::npos) << hover(5);
  EXPECT_NE(hover(5).find("> 0"), std::string::npos) << hover(5);
  EXPECT_EQ(hover(6), "");
  // The hover's range is the name's, in UTF-16 units: 'décalage' at 23..31 of line 3.
  EXPECT_EQ((*client_.Response(2))["result"]["range"], Range(3, 23, 31));
}

TEST_F(LspSession, GoesToDefinitions) {
  Open(kScene);
  client_.Request(2, "textDocument/definition", At(8, 0));   // rangée → its header
  client_.Request(3, "textDocument/definition", At(3, 25));  // décalage → its let
  client_.Request(4, "textDocument/definition", At(8, 7));   // 球 → its let
  client_.Request(5, "textDocument/definition", At(4, 14));  // n → the parameter
  Finish();
  const auto target = [&](int id) { return (*client_.Response(id))["result"]; };
  EXPECT_EQ(target(2)["uri"], kUri);
  EXPECT_EQ(target(2)["range"], Range(1, 5, 11));
  EXPECT_EQ(target(3)["range"], Range(0, 4, 12));
  EXPECT_EQ(target(4)["range"], Range(7, 4, 5));
  EXPECT_EQ(target(5)["range"], Range(1, 28, 29));
}

std::set<std::string> Labels(const json& items) {
  std::set<std::string> labels;
  for (const json& item : items) labels.insert(item["label"].get<std::string>());
  return labels;
}

TEST_F(LspSession, CompletesPropertiesOfTheBlockAndVisibleNames) {
  Open(kScene);
  client_.Request(2, "textDocument/completion", At(7, 15));  // in the sphere block
  client_.Request(3, "textDocument/completion", At(4, 4));   // in the procedure
  Finish();
  const std::set<std::string> in_sphere = Labels((*client_.Response(2))["result"]);
  for (const char* expected :
       {"center", "radius", "color", "kd", "décalage", "rangée", "sin", "let"})
    EXPECT_TRUE(in_sphere.count(expected)) << expected;
  EXPECT_FALSE(in_sphere.count("shift"));  // a plane's
  EXPECT_FALSE(in_sphere.count("球"));     // the let being defined
  const std::set<std::string> in_procedure = Labels((*client_.Response(3))["result"]);
  for (const char* expected : {"o", "n", "décalage", "rangée", "put", "if"})
    EXPECT_TRUE(in_procedure.count(expected)) << expected;
  EXPECT_FALSE(in_procedure.count("球"));      // written below the procedure
  EXPECT_FALSE(in_procedure.count("radius"));  // not in a block
}

TEST_F(LspSession, ListsProceduresAndTopLevelLets) {
  Open(kScene);
  client_.Request(2, "textDocument/documentSymbol", {{"textDocument", {{"uri", kUri}}}});
  Finish();
  const json& symbols = (*client_.Response(2))["result"];
  ASSERT_EQ(symbols.size(), 3u);
  EXPECT_EQ(symbols[0]["name"], "décalage");
  EXPECT_EQ(symbols[0]["kind"], 13);
  EXPECT_EQ(symbols[1]["name"], "rangée");
  EXPECT_EQ(symbols[1]["kind"], 12);
  EXPECT_EQ(symbols[1]["range"]["start"]["line"], 1);
  EXPECT_EQ(symbols[1]["range"]["end"]["line"], 6);
  EXPECT_EQ(symbols[2]["name"], "球");
}

TEST_F(LspSession, AnswersBadInputWithErrorsNotCrashes) {
  client_.Send({{"jsonrpc", "2.0"}, {"id", 5}, {"method", "no/such/method"}});
  client_.Request(6, "textDocument/hover", {{"textDocument", {{"uri", kUri}}}});  // not open
  client_.Request(7, "textDocument/didOpen", {{"textDocument", 3}});              // bad parameters
  const std::string garbage = "{not json";
  std::ostringstream framed;
  EXPECT_EQ(Finish(), 0);
  EXPECT_EQ((*client_.Response(5))["error"]["code"], -32601);
  EXPECT_TRUE((*client_.Response(6))["result"].is_null());
  EXPECT_TRUE(client_.Response(7)->contains("error"));
}

TEST(LspServer, ExitWithoutShutdownIsStatus1) {
  Client client;
  client.Notify("exit", nullptr);
  EXPECT_EQ(client.Run(), 1);
}

TEST(Uri, DecodesAndEncodesPaths) {
  EXPECT_EQ(PathOfUri("file:///tmp/lsp%20test/r%C3%A9p.scn"), "/tmp/lsp test/rép.scn");
  EXPECT_EQ(UriOfPath("/tmp/lsp test/rép.scn"), "file:///tmp/lsp%20test/r%C3%A9p.scn");
  EXPECT_EQ(PathOfUri("untitled:1"), "");
}

}  // namespace
}  // namespace lancer::serve

namespace lancer::serve {
namespace {

// The extensions: functions with a result type, for loops, vectors and their components,
// includes.
const char* const kExtended =
    "include \"parts/colours.scn\"\n"                   // 0
    "func aire(flottant r) : flottant\n"                // 1
    "  return pi * r * r\n"                             // 2
    "end\n"                                             // 3
    "let v = [1, 2, 3]\n"                               // 4
    "let n = normalize(v)\n"                            // 5
    "let c = v.x + 1\n"                                 // 6
    "let a = aire(2)\n"                                 // 7
    "for i = 1 to 3 do\n"                               // 8
    "  put sphere center i, 0, 0 radius aire(1) end\n"  // 9
    "end\n"                                             // 10
    "for x = 0 to 1 step 0.5\n"                         // 11
    "  let k = x\n"                                     // 12
    "end\n";                                            // 13

TEST(SymbolIndex, KnowsFunctionsLoopsVectorsAndIncludes) {
  const SymbolIndex index = SymbolIndex::Build(kExtended);
  std::map<std::string, const Definition*> by_name;
  for (const Definition& d : index.definitions()) by_name[d.name] = &d;
  ASSERT_TRUE(by_name.count("aire"));
  EXPECT_EQ(by_name["aire"]->kind, DefinitionKind::kFunction);
  EXPECT_EQ(by_name["aire"]->signature, "func aire(flottant r) : flottant");
  EXPECT_EQ(by_name["v"]->type, "vecteur");
  EXPECT_EQ(by_name["n"]->type, "vecteur");
  EXPECT_EQ(by_name["c"]->type, "flottant");
  EXPECT_EQ(by_name["a"]->type, "flottant");
  EXPECT_EQ(by_name["i"]->kind, DefinitionKind::kLoopVariable);
  EXPECT_EQ(by_name["i"]->type, "entier");
  EXPECT_EQ(by_name["x"]->type, "flottant");
  EXPECT_EQ(by_name["k"]->type, "flottant");
  ASSERT_EQ(index.includes().size(), 1u);
  EXPECT_EQ(index.includes()[0].path, "parts/colours.scn");
  const std::string text = kExtended;
  // The loop variable is visible in its body only; 'x' of 'v.x' is a component, no reference.
  EXPECT_NE(index.Resolve("i", static_cast<std::uint32_t>(text.find("i, 0, 0"))), nullptr);
  EXPECT_EQ(index.Resolve("i", static_cast<std::uint32_t>(text.find("for x"))), nullptr);
  EXPECT_EQ(index.ReferenceAt(static_cast<std::uint32_t>(text.find("x + 1"))), nullptr);
  // The sphere block inside the loop is found, and the 'end's close the right constructs.
  EXPECT_EQ(index.BlockAt(static_cast<std::uint32_t>(text.find("radius"))),
            lang::ObjectKind::kSphere);
  EXPECT_EQ(index.BlockAt(static_cast<std::uint32_t>(text.find("let k"))), std::nullopt);
}

TEST_F(LspSession, FunctionsAndIncludes) {
  Open(kExtended);
  client_.Request(2, "textDocument/hover", At(7, 9));        // aire(2)
  client_.Request(3, "textDocument/definition", At(9, 38));  // aire(1) → its header
  client_.Request(4, "textDocument/definition", At(0, 12));  // the included file
  client_.Request(5, "textDocument/hover", At(9, 20));       // i
  client_.Request(6, "textDocument/documentSymbol", {{"textDocument", {{"uri", kUri}}}});
  Finish();
  const auto result = [&](int id) { return (*client_.Response(id))["result"]; };
  EXPECT_NE(
      result(2)["contents"]["value"].get<std::string>().find("func aire(flottant r) : flottant"),
      std::string::npos);
  EXPECT_EQ(result(3)["range"], Range(1, 5, 9));
  // Relative to the scene's folder (the URI's path is /tmp/lsp test/rép.scn).
  EXPECT_EQ(result(4)["uri"], "file:///tmp/lsp%20test/parts/colours.scn");
  EXPECT_NE(result(5)["contents"]["value"].get<std::string>().find("for i: entier"),
            std::string::npos);
  std::set<std::string> names;
  for (const json& symbol : result(6)) names.insert(symbol["name"].get<std::string>());
  EXPECT_EQ(names, (std::set<std::string>{"aire", "v", "n", "c", "a"}));
}

}  // namespace
}  // namespace lancer::serve

namespace lancer::serve {
namespace {

TEST_F(LspSession, FlagsAndWordsAreProperties) {
  // A flag takes no value: the name after it is the next property.
  Open("put sphere center 0, 0, 5 radius 1 fresnel ior 1.5 pattern checker end\n");
  client_.Request(2, "textDocument/hover", At(0, 37));  // fresnel
  client_.Request(3, "textDocument/hover", At(0, 45));  // ior
  client_.Request(4, "textDocument/hover", At(0, 53));  // pattern
  Finish();
  const auto hover = [&](int id) {
    const json& result = (*client_.Response(id))["result"];
    return result.is_null() ? std::string() : result["contents"]["value"].get<std::string>();
  };
  EXPECT_NE(hover(2).find("a flag, no value"), std::string::npos) << hover(2);
  EXPECT_NE(hover(3).find("index of refraction"), std::string::npos) << hover(3);
  EXPECT_NE(hover(4).find("a word"), std::string::npos) << hover(4);
}

}  // namespace
}  // namespace lancer::serve
