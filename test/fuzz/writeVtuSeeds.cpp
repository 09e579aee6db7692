// writeVtuSeeds DIR: writes the seed corpus of the particle-file fuzz target: valid files from
// writeParticles (0, 1 and 7 particles, 2D and 3D), the same data through VTK's writer in its
// other encodings and compressors, the hand-written ASCII file and broken variants of it, and
// truncated copies (with and without a closing </VTKFile> put back).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>

#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "VtuSamples.hpp"
#include "io/ParticleFile.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

/// Reads `from` with VTK and writes it to `to` with the writer set up by `setup`.
void rewrite(const fs::path& from, const fs::path& to, const std::function<void(vtkXMLUnstructuredGridWriter&)>& setup)
{
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(from.c_str());
    reader->Update();
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetInputData(reader->GetOutput());
    writer->SetFileName(to.c_str());
    setup(*writer);
    if (!writer->Write()) throw std::runtime_error("cannot write " + to.string());
}

} // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: writeVtuSeeds DIR\n";
        return 1;
    }
    const fs::path dir = argv[1];
    fs::create_directories(dir);
    try {
        writeParticles(dir / "empty3D.vtu", fuzz::sampleParticles(0, 3));
        writeParticles(dir / "one2D.vtu", fuzz::sampleParticles(1, 2));
        const fs::path seven = dir / "seven3D.vtu";
        writeParticles(seven, fuzz::sampleParticles(7, 3));

        rewrite(seven, dir / "seven_ascii.vtu", [](auto& w) { w.SetDataModeToAscii(); });
        rewrite(seven, dir / "seven_inlineBase64.vtu", [](auto& w) { w.SetDataModeToBinary(); });
        rewrite(seven, dir / "seven_appendedBase64.vtu", [](auto& w) {
            w.SetDataModeToAppended();
            w.EncodeAppendedDataOn();
        });
        rewrite(seven, dir / "seven_raw.vtu", [](auto& w) {
            w.SetDataModeToAppended();
            w.EncodeAppendedDataOff();
            w.SetCompressorTypeToNone();
            w.SetHeaderTypeToUInt32();
        });
        rewrite(seven, dir / "seven_lz4.vtu", [](auto& w) {
            w.SetDataModeToAppended();
            w.EncodeAppendedDataOff();
            w.SetCompressorTypeToLZ4();
        });
        rewrite(seven, dir / "seven_lzma.vtu", [](auto& w) {
            w.SetDataModeToBinary();
            w.SetCompressorTypeToLZMA();
        });

        const std::string ascii = fuzz::asciiVtu();
        fuzz::writeBytes(dir / "hand_ascii.vtu", ascii);
        fuzz::writeBytes(dir / "hand_pFloat64.vtu",
                         fuzz::replace(ascii, R"(type="Float32" Name="p")", R"(type="Float64" Name="p")"));
        fuzz::writeBytes(dir / "hand_rhoShort.vtu", fuzz::replace(ascii, ">1000 1001 1002<", ">1000 1001<"));
        fuzz::writeBytes(dir / "hand_moreCellsThanPoints.vtu",
                         fuzz::replace(ascii, R"(NumberOfCells="3")", R"(NumberOfCells="4")"));

        const std::string bytes = fuzz::readBytes(seven);
        for (double fraction : {0.3, 0.6, 0.95}) {
            const std::string cut = bytes.substr(0, std::size_t(fraction * double(bytes.size())));
            const std::string tag = std::to_string(int(fraction * 100));
            fuzz::writeBytes(dir / ("seven_cut" + tag + ".vtu"), cut);
            fuzz::writeBytes(dir / ("seven_cut" + tag + "_closed.vtu"), cut + "\n</AppendedData>\n</VTKFile>\n");
        }
    } catch (const std::exception& e) {
        std::cerr << "writeVtuSeeds: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
