// Dictionary tests: every syntax feature of OpenFOAM dictionaries we support, one by one, and
// every error message (file, line, what was expected).
#define BOOST_TEST_MODULE core_Dictionary
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <fstream>
#include <random>

#include "core/dictionary/Dictionary.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

// A fresh folder under the system temp folder, removed at the end of the test.
struct TempDir
{
    fs::path path;
    TempDir()
    {
        std::random_device rd;
        path = fs::temp_directory_path() / ("pcisphDictTest-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    fs::path write(const std::string& rel, const std::string& text) const
    {
        const fs::path p = path / rel;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p;
    }
};

// The message of the InputError that f throws (fails the test if none is thrown).
template <class F> std::string errorOf(F f)
{
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    BOOST_ERROR("no InputError was thrown");
    return "";
}

bool contains(const std::string& s, const std::string& part)
{
    if (s.find(part) != std::string::npos) return true;
    BOOST_TEST_MESSAGE("'" << s << "' does not contain '" << part << "'");
    return false;
}

} // namespace

BOOST_AUTO_TEST_CASE(headerCommentsAndScalars)
{
    const auto d = Dictionary::parse(R"(/* a banner
   over lines */
FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
// a comment
endTime   10; // trailing comment
deltaT    1e-3;
name      "two words";
flag      on;
count     -42;
)",
                                     "system/controlDict");
    BOOST_TEST(d.keywords() == (std::vector<std::string>{"endTime", "deltaT", "name", "flag", "count"}));
    BOOST_TEST(d.get<double>("endTime") == 10.0);
    BOOST_TEST(d.get<double>("deltaT") == 1e-3);
    BOOST_TEST(d.get<std::string>("name") == "two words");
    BOOST_TEST(d.get<bool>("flag"));
    BOOST_TEST(d.get<int>("count") == -42);
    BOOST_TEST(d.get<long>("count") == -42L);
    BOOST_TEST(d.lineOf("deltaT") == 6);
    BOOST_TEST(d.found("FoamFile"));
    BOOST_TEST(d.subDict("FoamFile").get<std::string>("object") == "controlDict");
    BOOST_TEST(d.fileName() == "system/controlDict");
}

BOOST_AUTO_TEST_CASE(switches)
{
    const auto d = Dictionary::parse("a yes; b no; c true; d false; e on; f off; g maybe;");
    BOOST_TEST(d.get<bool>("a"));
    BOOST_TEST(!d.get<bool>("b"));
    BOOST_TEST(d.get<bool>("c"));
    BOOST_TEST(!d.get<bool>("d"));
    BOOST_TEST(d.get<bool>("e"));
    BOOST_TEST(!d.get<bool>("f"));
    BOOST_TEST(contains(errorOf([&] { d.get<bool>("g"); }), "expected a switch"));
}

BOOST_AUTO_TEST_CASE(nestedDictionaries)
{
    const auto d = Dictionary::parse(R"(solver PCISPH;
PCISPH
{
    minIterations 3;
    limits { maxDensityError 0.01; }
}
)",
                                     "./system/./sphSolution");
    BOOST_TEST(d.fileName() == "system/sphSolution"); // "./" segments are dropped
    BOOST_TEST(d.isDict("PCISPH"));
    BOOST_TEST(!d.isDict("solver"));
    const Dictionary& p = d.subDict("PCISPH");
    BOOST_TEST(p.get<int>("minIterations") == 3);
    BOOST_TEST(p.line() == 2);
    BOOST_TEST(p.subDict("limits").scopedName() == "PCISPH.limits");
    BOOST_TEST(p.subDict("limits").get<double>("maxDensityError") == 0.01);
    BOOST_TEST(d.foundScoped("PCISPH.limits.maxDensityError"));
    BOOST_TEST(d.foundScoped("PCISPH/limits/maxDensityError"));
    BOOST_TEST(!d.foundScoped("PCISPH.limits.other"));
    // A copy outlives the tree it came from and still names itself.
    Dictionary copy = Dictionary::parse("a { b { c 1; } }").subDict("a").subDict("b");
    BOOST_TEST(copy.scopedName() == "a.b");
    BOOST_TEST(copy.get<int>("c") == 1);
}

BOOST_AUTO_TEST_CASE(listsAndVectors)
{
    const auto d = Dictionary::parse(R"(plain (1 2 3.5);
counted 3(4 5 6);
uniform 4{0.5};
words (p U "k epsilon");
g (0 -9.81 0);
points ((0 0 0) (1 2 3));
countedPoints 2((0 0 0)(1 1 1));
ints (1 2 3);
bad 3(1 2);
)");
    BOOST_TEST(d.get<std::vector<double>>("plain") == (std::vector<double>{1, 2, 3.5}));
    BOOST_TEST(d.get<std::vector<double>>("counted") == (std::vector<double>{4, 5, 6}));
    BOOST_TEST(d.get<std::vector<double>>("uniform") == (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
    BOOST_TEST(d.get<std::vector<std::string>>("words") == (std::vector<std::string>{"p", "U", "k epsilon"}));
    BOOST_TEST(d.get<Vec3>("g") == (Vec3{0, -9.81, 0}));
    const auto pts = d.get<std::vector<Vec3>>("points");
    BOOST_TEST(pts.size() == 2u);
    BOOST_TEST(pts[1] == (Vec3{1, 2, 3}));
    BOOST_TEST(d.get<std::vector<Vec3>>("countedPoints").size() == 2u);
    BOOST_TEST(d.get<std::vector<int>>("ints") == (std::vector<int>{1, 2, 3}));
    BOOST_TEST(contains(errorOf([&] { d.get<std::vector<double>>("bad"); }), "announces 3 elements but holds 2"));
    BOOST_TEST(d.valueText("counted") == "3 ( 4 5 6 )");
    BOOST_TEST(d.valueText("uniform") == "4 { 0.5 }");
}

BOOST_AUTO_TEST_CASE(dimensionedValues)
{
    const auto d = Dictionary::parse(R"(rho0 [1 -3 0 0 0 0 0] 1000;
nu   nu [0 2 -1 0 0 0 0] 1e-06;
g    [0 1 -2 0 0 0 0] (0 -9.81 0);
)",
                                     "constant/transportProperties");
    BOOST_TEST(d.get<double>("rho0") == 1000.0);
    BOOST_TEST(d.get<double>("nu") == 1e-6);
    BOOST_TEST(d.get<Vec3>("g").y == -9.81);
    BOOST_TEST(d.valueText("rho0") == "[ 1 -3 0 0 0 0 0 ] 1000");
}

BOOST_AUTO_TEST_CASE(regexKeys)
{
    const auto d = Dictionary::parse(R"D("(U|k)" 1;
"p.*" 2;
pExact 3;
"p.*Final" 4;
"div(phi,U)" Gauss linear;
)D");
    BOOST_TEST(d.get<int>("U") == 1);
    BOOST_TEST(d.get<int>("k") == 1);
    BOOST_TEST(d.get<int>("prgh") == 2);
    BOOST_TEST(d.get<int>("pExact") == 3); // an exact keyword beats any pattern
    BOOST_TEST(d.get<int>("pFinal") == 4); // of matching patterns, the last one wins
    BOOST_TEST(!d.found("epsilon"));
    BOOST_TEST(d.valueText("div(phi,U)") == "Gauss linear"); // a quoted keyword matches itself
}

BOOST_AUTO_TEST_CASE(macros)
{
    const auto d = Dictionary::parse(R"(rho 1000;
top { a 1; inner { b 2; } }
x $rho;
y $top.inner.b;
z ${top.a};
s $top/inner/b;
inlet { type fixedValue; value uniform 1; }
outlet { $inlet; value uniform 2; }
copy $inlet;
nested
{
    level 5;
    sub { up $..level; root $:top.a; here 7; again $.here; bare $rho; braced ${..level}; rootBraced ${:top.inner.b}; }
}
list ($rho $rho);
boundaryField { ".*" { v $rho; } }
)");
    BOOST_TEST(d.get<double>("x") == 1000.0);
    BOOST_TEST(d.get<int>("y") == 2);
    BOOST_TEST(d.get<int>("z") == 1);
    BOOST_TEST(d.get<int>("s") == 2);
    BOOST_TEST(d.subDict("outlet").get<std::string>("type") == "fixedValue");
    BOOST_TEST(d.subDict("outlet").valueText("value") == "uniform 2");
    BOOST_TEST(d.valueText("copy") == "type fixedValue ; value uniform 1 ;"); // as OpenFOAM expands it
    const auto& sub = d.subDict("nested").subDict("sub");
    BOOST_TEST(sub.get<int>("up") == 5);
    BOOST_TEST(sub.get<int>("root") == 1);
    BOOST_TEST(sub.get<int>("again") == 7);
    BOOST_TEST(sub.get<int>("bare") == 1000);
    BOOST_TEST(sub.get<int>("braced") == 5);
    BOOST_TEST(sub.get<int>("rootBraced") == 2);
    BOOST_TEST(d.get<std::vector<double>>("list") == (std::vector<double>{1000, 1000}));
    // A $variable never matches a pattern keyword (the ".*" here would otherwise catch $rho).
    BOOST_TEST(d.subDict("boundaryField").subDict("anyPatch").get<double>("v") == 1000.0);
}

BOOST_AUTO_TEST_CASE(environmentVariablesAndVerbatim)
{
    ::setenv("PCISPH_TEST_VALUE", "42", 1);
    const auto d = Dictionary::parse("a $PCISPH_TEST_VALUE;\ncode #{ int x; // not a comment\n #};\n");
    BOOST_TEST(d.get<int>("a") == 42);
    BOOST_TEST(d.valueText("code") == "#{ int x; // not a comment\n #}");
}

BOOST_AUTO_TEST_CASE(includes)
{
    TempDir t;
    t.write("system/common", "deltaT 0.5;\nsub { a 1; }\n");
    t.write("system/more/extra", "extra 3;\n");
    const fs::path file = t.write("system/controlDict",
                                  "#include \"common\"\n#includeIfPresent \"missing\"\n#include \"more/extra\"\n"
                                  "sub { b 2; }\nend $deltaT;\n");
    const auto d = Dictionary::read(file);
    BOOST_TEST(d.get<double>("deltaT") == 0.5);
    BOOST_TEST(d.get<int>("extra") == 3);
    BOOST_TEST(d.subDict("sub").get<int>("a") == 1); // sub-dictionaries merge by default
    BOOST_TEST(d.subDict("sub").get<int>("b") == 2);
    BOOST_TEST(d.get<double>("end") == 0.5);
    // An error inside an included file names that file.
    t.write("system/broken", "x (1 2;\n");
    const fs::path bad = t.write("system/uses", "#include \"broken\"\n");
    BOOST_TEST(contains(errorOf([&] { Dictionary::read(bad); }), "broken line 1"));
    // <case> and $FOAM_CASE point at the case folder (the one holding system/).
    t.write("constant/shared", "shared 9;\n");
    const fs::path c = t.write("system/caseRel",
                               "#include \"<case>/constant/shared\"\n#include \"$FOAM_CASE/constant/shared\"\n");
    BOOST_TEST(Dictionary::read(c).get<int>("shared") == 9);
}

BOOST_AUTO_TEST_CASE(includeEtc)
{
    TempDir t;
    t.write("etc/caseDicts/myDefaults", "kernel LiuQuartic;\n");
    DictionaryReadOptions opts;
    opts.etcDirs = {t.path / "etc"};
    const auto d = Dictionary::parse("#includeEtc \"caseDicts/myDefaults\"\n", "system/x", opts);
    BOOST_TEST(d.get<std::string>("kernel") == "LiuQuartic");
    BOOST_TEST(contains(errorOf([&] { Dictionary::parse("#includeEtc \"caseDicts/nothere\"\n", "system/x", opts); }),
                        "#includeEtc: cannot find 'caseDicts/nothere' in system/x line 1"));
    // $PCISPH_ETC is searched when no directories are given.
    ::setenv("PCISPH_ETC", (t.path / "etc").c_str(), 1);
    BOOST_TEST(Dictionary::parse("#includeEtc \"caseDicts/myDefaults\"\n").get<std::string>("kernel") == "LiuQuartic");
    ::unsetenv("PCISPH_ETC");
}

BOOST_AUTO_TEST_CASE(includeEtcOpenFoam)
{
    // OpenFOAM's etc/ ($FOAM_ETC, else $WM_PROJECT_DIR/etc) is searched after ours.
    TempDir t;
    t.write("ours/caseDicts/both", "from ours;\n");
    t.write("foam/etc/caseDicts/both", "from foam;\n");
    t.write("foam/etc/caseDicts/postProcessing/forces/forces.cfg", "type forces;\n");
    ::setenv("PCISPH_ETC", (t.path / "ours").c_str(), 1);
    ::setenv("FOAM_ETC", (t.path / "foam/etc").c_str(), 1);
    BOOST_TEST(Dictionary::parse("#includeEtc \"caseDicts/both\"\n").get<std::string>("from") == "ours");
    BOOST_TEST(
        Dictionary::parse("#includeEtc \"caseDicts/postProcessing/forces/forces.cfg\"\n").get<std::string>("type") ==
        "forces");
    // A file in neither place: the message names the file, the line and every folder searched.
    const std::string e = errorOf([&] { Dictionary::parse("a 1;\n#includeEtc \"caseDicts/nothere\"\n", "system/x"); });
    BOOST_TEST(contains(e, "#includeEtc: cannot find 'caseDicts/nothere' in system/x line 2"));
    BOOST_TEST(contains(e, (t.path / "ours").string()));
    BOOST_TEST(contains(e, (t.path / "foam/etc").string()));
    // Without $FOAM_ETC, $WM_PROJECT_DIR/etc.
    ::unsetenv("FOAM_ETC");
    ::setenv("WM_PROJECT_DIR", (t.path / "foam").c_str(), 1);
    BOOST_TEST(
        Dictionary::parse("#includeEtc \"caseDicts/postProcessing/forces/forces.cfg\"\n").get<std::string>("type") ==
        "forces");
    ::unsetenv("WM_PROJECT_DIR");
    ::unsetenv("PCISPH_ETC");
    BOOST_TEST(
        contains(errorOf([&] { Dictionary::parse("#includeEtc \"caseDicts/postProcessing/forces/forces.cfg\"\n"); }),
                 "cannot find"));
}

BOOST_AUTO_TEST_CASE(projectEtcDefaults)
{
    // The defaults shipped in etc/caseDicts hold the values of case-format.md.
    const auto schemes = Dictionary::parse("#includeEtc \"caseDicts/sphSchemes.defaults\"\n");
    BOOST_TEST(schemes.get<std::string>("kernel") == "LiuQuartic");
    BOOST_TEST(schemes.get<double>("hByDp") == 1.15);
    const auto solution = Dictionary::parse("#includeEtc \"caseDicts/sphSolution.defaults\"\n");
    BOOST_TEST(solution.get<std::string>("solver") == "PCISPH");
    const auto& p = solution.subDict("PCISPH");
    BOOST_TEST(p.get<int>("minIterations") == 3);
    BOOST_TEST(p.get<int>("maxIterations") == 18);
    BOOST_TEST(p.get<double>("maxDensityError") == 0.01);
    // A case overrides a default after including it.
    const auto over = Dictionary::parse("#includeEtc \"caseDicts/sphSchemes.defaults\"\nhByDp 1.3;\n");
    BOOST_TEST(over.get<double>("hByDp") == 1.3);
}

BOOST_AUTO_TEST_CASE(includeFunc)
{
    TempDir t;
    t.write("system/myProbes", "myProbes { type probes; fields (p); writeControl timeStep; }\n");
    t.write("etc/caseDicts/functions/gauges/heights", "type interfaceHeight; locations ((0 0 0));\n");
    DictionaryReadOptions opts;
    opts.etcDirs = {t.path / "etc"};
    const fs::path file = t.write("system/controlDict",
                                  "functions\n{\n    #includeFunc myProbes(fields=(p U), writeInterval=2)\n"
                                  "    #includeFunc heights\n    #includeFunc heights(rho)\n}\n");
    const auto d = Dictionary::read(file, opts);
    const auto& f = d.subDict("functions");
    BOOST_TEST(f.keywords() ==
               (std::vector<std::string>{"myProbes(fields=(pU),writeInterval=2)", "heights", "heights(rho)"}));
    // A bare argument names the fields, as OpenFOAM's #includeFunc mag(U) does.
    BOOST_TEST(f.subDict("heights(rho)").get<std::vector<std::string>>("fields") == (std::vector<std::string>{"rho"}));
    const auto& p = f.subDict("myProbes(fields=(pU),writeInterval=2)");
    BOOST_TEST(p.get<std::string>("type") == "probes");
    BOOST_TEST(p.get<std::vector<std::string>>("fields") == (std::vector<std::string>{"p", "U"}));
    BOOST_TEST(p.get<int>("writeInterval") == 2);
    BOOST_TEST(f.subDict("heights").get<std::string>("type") == "interfaceHeight");
    const fs::path bad = t.write("system/badDict", "functions { #includeFunc nothing }\n");
    BOOST_TEST(contains(errorOf([&] { Dictionary::read(bad, opts); }), "#includeFunc: no function 'nothing'"));
}

BOOST_AUTO_TEST_CASE(removeAndInputMode)
{
    const auto d = Dictionary::parse(R"(a 1; b 2; c 3; "tmp.*" 4; tmpX 5;
#remove b
#remove (c "tmp.*")
sub { x 1; y 2; }
sub { y 3; }
#inputMode overwrite
over { x 1; y 2; }
over { y 3; }
#inputMode protect
a 100;
#inputMode warn
a 200;
#inputMode merge
merged 1;
merged 2;
)");
    BOOST_TEST(d.keywords() == (std::vector<std::string>{"a", "sub", "over", "merged"}));
    BOOST_TEST(d.get<int>("a") == 1); // protect and warn keep the first value
    BOOST_TEST(d.subDict("sub").get<int>("x") == 1);
    BOOST_TEST(d.subDict("sub").get<int>("y") == 3);
    BOOST_TEST(!d.subDict("over").found("x")); // overwrite replaces the whole dictionary
    BOOST_TEST(d.get<int>("merged") == 2);
    BOOST_TEST(errorOf([&] { Dictionary::parse("#inputMode error\na 1;\na 2;\n", "d"); }) ==
               "duplicate keyword 'a' (#inputMode error) in d line 3; first given in d line 2");
    BOOST_TEST(
        errorOf([&] { Dictionary::parse("#inputMode sometimes\n", "d"); }) ==
        "unknown #inputMode 'sometimes' in d line 1; expected one of merge, overwrite, protect, warn, error, default");
}

BOOST_AUTO_TEST_CASE(typedLookupsAndDefaults)
{
    const auto d = Dictionary::parse(R"(FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application pcisphFoam;
endTime 1;
deltaT fast;
writeControl sometimes;
maxCo 5;
counts 2.5;
)",
                                     "system/controlDict");
    BOOST_TEST(d.getOrDefault<double>("startTime", 0.25) == 0.25);
    BOOST_TEST(d.getOrDefault<double>("endTime", 7.0) == 1.0);
    BOOST_TEST(errorOf([&] { d.getOrDefault<double>("deltaT", 1.0); }) ==
               "expected a number for 'deltaT' in system/controlDict line 4; found 'fast'");
    BOOST_TEST(errorOf([&] { d.get<int>("counts"); }) ==
               "expected an integer for 'counts' in system/controlDict line 7; found '2.5'");
    BOOST_TEST(errorOf([&] { d.get<double>("stopAt"); }) == "missing keyword 'stopAt' in system/controlDict");
    BOOST_TEST(d.getInRange<double>("maxCo", 0.0, 10.0) == 5.0);
    BOOST_TEST(errorOf([&] { d.getInRange<double>("maxCo", 0.0, 1.0); }) ==
               "'maxCo' is 5, out of range [0, 1] in system/controlDict line 6");
    BOOST_TEST(d.getInRangeOrDefault<int>("purgeWrite", 0, 10, 0) == 0);
    BOOST_TEST(errorOf([&] {
                   d.getWord("writeControl", {"timeStep", "runTime", "adjustableRunTime"});
               }) ==
               "unknown writeControl 'sometimes' in system/controlDict line 5; expected one of timeStep, runTime, "
               "adjustableRunTime");
    BOOST_TEST(d.getWordOrDefault("stopAt", {"endTime", "writeNow"}, "endTime") == "endTime");
    BOOST_TEST(d.getWord("application", {"pcisphFoam"}) == "pcisphFoam");
    BOOST_TEST(errorOf([&] { d.error("maxCo", "maxCo must be below 1 for PCISPH"); }) ==
               "maxCo must be below 1 for PCISPH in system/controlDict line 6");
    const auto s = Dictionary::parse("PCISPH { maxIterations many; }", "system/sphSolution");
    BOOST_TEST(contains(errorOf([&] { s.subDict("PCISPH").get<int>("maxIterations"); }),
                        "expected an integer for 'PCISPH.maxIterations' in system/sphSolution line 1"));
    BOOST_TEST(errorOf([&] { s.subDict("PCISPH").get<int>("minIterations"); }) ==
               "missing keyword 'PCISPH.minIterations' in system/sphSolution line 1");
    BOOST_TEST(contains(errorOf([&] { s.subDict("solver"); }), "missing sub-dictionary 'solver'"));
}

BOOST_AUTO_TEST_CASE(unknownKeywordSuggestion)
{
    std::string text =
        "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n    object controlDict;\n}\n";
    for (int line = 8; line < 21; ++line) text += "\n";
    text += "endtime 10;\n"; // line 21
    const auto d = Dictionary::parse(text, "system/controlDict");
    const std::vector<std::string> known = {"application", "startTime", "endTime", "deltaT"};
    BOOST_TEST(errorOf([&] { d.checkKeywords(known); }) ==
               "unknown keyword 'endtime' in system/controlDict line 21; did you mean 'endTime'?");
    const auto far = Dictionary::parse("zzz 1;", "system/controlDict");
    BOOST_TEST(
        errorOf([&] { far.checkKeywords(known); }) ==
        "unknown keyword 'zzz' in system/controlDict line 1; expected one of application, startTime, endTime, deltaT");
    Dictionary::parse("endTime 1; deltaT 1;", "x").checkKeywords(known); // all known: no error
}

BOOST_AUTO_TEST_CASE(syntaxErrors)
{
    BOOST_TEST(contains(errorOf([] { Dictionary::read("no/such/dir/controlDict"); }),
                        "cannot open dictionary file (no such file or not readable) in no/such/dir/controlDict"));
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\nb (1 2 3;\n", "f"); }) ==
               "unterminated list '(' in the value of 'b' in f line 2; missing ')'");
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\nb \"abc;\n", "f"); }) ==
               "unterminated string in f line 2; missing closing '\"'");
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\n/* open\n\n", "f"); }) ==
               "unterminated comment '/*' in f line 2; missing '*/'");
    BOOST_TEST(errorOf([] { Dictionary::parse("sub\n{\n    a 1\n}\n", "f"); }) ==
               "missing ';' after the value of 'a' in f line 3; found '}' at line 4");
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\nb 2", "f"); }) ==
               "missing ';' after the value of 'b' (end of file reached) in f line 2");
    // A ';' forgotten between two entries shows when the value is read.
    const auto d = Dictionary::parse("endTime 10\ndeltaT 0.1;\n", "system/controlDict");
    BOOST_TEST(errorOf([&] { d.get<double>("endTime"); }) ==
               "expected a number for 'endTime' in system/controlDict line 1; found '10 deltaT 0.1'; missing ';' "
               "at the end of line 1?");
    BOOST_TEST(errorOf([&] { d.get<double>("deltaT"); }) ==
               "missing keyword 'deltaT' in system/controlDict; the value of 'endTime' runs on into it: missing ';' "
               "at the end of line 1?");
    BOOST_TEST(contains(errorOf([&] { d.getOrDefault<double>("deltaT", 1.0); }), "runs on into it"));
    BOOST_TEST(contains(errorOf([&] { d.getInRangeOrDefault<double>("deltaT", 0, 1, 1.0); }), "runs on into it"));
    BOOST_TEST(errorOf([] { Dictionary::parse("sub { a 1; }\n}\n", "f"); }) ==
               "unexpected '}' (no dictionary is open) in f line 2");
    BOOST_TEST(errorOf([] { Dictionary::parse("sub { a 1;\n", "f"); }) ==
               "unterminated dictionary 'sub' (missing '}') in f line 1");
    BOOST_TEST(errorOf([] { Dictionary::parse("a (1 2];\n", "f"); }) ==
               "']' does not close '(' opened at line 1 in f line 1; expected ')'");
    BOOST_TEST(errorOf([] { Dictionary::parse("(1 2);\n", "f"); }) == "expected a keyword, found '(' in f line 1");
}

BOOST_AUTO_TEST_CASE(directivesRejectedByName)
{
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\n#codeStream { code #{ #}; };\n", "f"); }) ==
               "unsupported directive '#codeStream' in f line 2; pcisphFoam does not evaluate code or expressions "
               "in dictionaries; write the value out");
    BOOST_TEST(contains(errorOf([] { Dictionary::parse("a #calc \"1+2\";\n", "f"); }),
                        "unsupported directive '#calc' in the value of 'a' in f line 1"));
    BOOST_TEST(contains(errorOf([] { Dictionary::parse("a #eval{ 1+2 };\n", "f"); }), "unsupported directive '#eval'"));
    BOOST_TEST(contains(errorOf([] { Dictionary::parse("#includeModel foo\n", "f"); }),
                        "unsupported directive '#includeModel' in f line 1"));
    BOOST_TEST(contains(errorOf([] { Dictionary::parse("\n#frobnicate x\n", "f"); }),
                        "unknown directive '#frobnicate' in f line 2"));
}

BOOST_AUTO_TEST_CASE(includeCycleAndRecursion)
{
    TempDir t;
    t.write("system/a", "#include \"b\"\n");
    t.write("system/b", "x 1;\n#include \"a\"\n");
    const std::string cycle = errorOf([&] { Dictionary::read(t.path / "system/a"); });
    BOOST_TEST(contains(cycle, "#include cycle: "));
    BOOST_TEST(contains(cycle, "/system/a -> "));
    BOOST_TEST(contains(cycle, "/system/b line 2"));
    const fs::path self = t.write("system/self", "#include \"self\"\n");
    BOOST_TEST(contains(errorOf([&] { Dictionary::read(self); }), "#include cycle"));

    BOOST_TEST(errorOf([] { Dictionary::parse("a $a;\n", "f"); }) ==
               "recursive variable '$a': it refers to the entry 'a' that is being defined in f line 1; a $variable "
               "can only refer to an entry defined before it");
    BOOST_TEST(
        contains(errorOf([] { Dictionary::parse("d { x 1; y { z $d; } }\n", "f"); }), "recursive variable '$d'"));
    BOOST_TEST(errorOf([] { Dictionary::parse("a 1;\nb $nothing;\n", "f"); }) ==
               "undefined variable '$nothing' in f line 2; no entry 'nothing' is defined before this line, nor an "
               "environment variable");
    // Redefining an entry from its earlier value is not a recursion (OpenFOAM's libs ($libs "x") idiom).
    BOOST_TEST(Dictionary::parse("a 1;\na ($a 2);\n").get<std::vector<int>>("a") == (std::vector<int>{1, 2}));
}

BOOST_AUTO_TEST_CASE(writingAndEditing)
{
    auto d = Dictionary::parse("a 1e-6;\nb 0.0010;\nc \"x y\";\nd 007;\nsub { e (0 0 1.50); }\n");
    BOOST_TEST(d.valueText("a") == "1e-06"); // numbers print as OpenFOAM prints them
    BOOST_TEST(d.valueText("b") == "0.001");
    BOOST_TEST(d.valueText("c") == "\"x y\"");
    BOOST_TEST(d.valueText("d") == "7");
    BOOST_TEST(d.valueText("sub") == "{ e ( 0 0 1.5 ); }");
    BOOST_TEST(d.get<double>("a") == 1e-6); // the value itself keeps full precision
    d.set("a", "2");
    d.set("new", "(1 2 3)");
    d.set("sub2", "{ f 1; }");
    d.remove("b");
    BOOST_TEST(d.keywords() == (std::vector<std::string>{"a", "c", "d", "sub", "new", "sub2"}));
    BOOST_TEST(d.get<int>("a") == 2);
    BOOST_TEST(d.subDict("sub2").get<int>("f") == 1);
    BOOST_TEST(d.subDict("sub2").scopedName() == "sub2");
    const std::string text = d.toString();
    const auto back = Dictionary::parse(text);
    BOOST_TEST(back.toString() == text);
    BOOST_TEST(back.get<std::vector<double>>("new") == (std::vector<double>{1, 2, 3}));
    BOOST_TEST(text.find("a               2;\n") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(hostileInputIsBounded)
{
    // A device is no dictionary: refused before it is read (/dev/zero would never end).
    BOOST_TEST(contains(errorOf([] { Dictionary::parse("#include \"/dev/zero\"\n", "f"); }),
                        "cannot include '/dev/zero': not a regular file in f line 1"));
    // Nesting is bounded (no stack overflow).
    std::string deep;
    for (int i = 0; i < 600; ++i) deep += "a { ";
    BOOST_TEST(contains(errorOf([&] { Dictionary::parse(deep, "f"); }), "dictionaries nested more than 500 deep"));
    // $variables that double at every step stop with a message, not by exhausting memory.
    std::string laughs = "a0 (x x);\n";
    for (int i = 1; i <= 40; ++i)
        laughs += "a" + std::to_string(i) + " ($a" + std::to_string(i - 1) + " $a" + std::to_string(i - 1) + ");\n";
    BOOST_TEST(
        contains(errorOf([&] { Dictionary::parse(laughs, "f"); }), "$variable expansion exceeds 2000000 tokens"));
    // A long list is fine.
    std::string list = "values (";
    for (int i = 0; i < 200000; ++i) list += std::to_string(i % 7) + " ";
    list += ");\n";
    const auto values = Dictionary::parse(list).get<std::vector<int>>("values");
    BOOST_TEST(values.size() == 200000u);
    BOOST_TEST(values[199999] == 199999 % 7);
}
