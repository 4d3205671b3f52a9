#include "io/image_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "core/error.h"
#include "io/atomic_file.h"
#include "temp_dir.h"

namespace pm {
namespace {

namespace fs = std::filesystem;
using pm::test::writeFile;

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
}

// Every test gets its own empty directory, removed afterwards.
class ImageIo : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = pm::test::freshTestDirectory("pm_image_io"); }
    void TearDown() override {
        fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
        fs::remove_all(dir_);
    }
    fs::path dir_;
};

// Distinct, awkward values (negative, tiny, huge, non-representable in half) so that any row
// swap, channel swap or precision loss shows.
Image testImage() {
    Image image(3, 2);
    const float values[] = {0.1f, -2.5f, 1e-30f, 3.0e9f, 0.333333f, 7.0f};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            const float v = values[y * 3 + x];
            image.at(x, y) = RGB(v, v * 0.5f + 0.01f * x, -v + y);
        }
    return image;
}

void expectSamePixels(const Image& a, const Image& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            EXPECT_EQ(a.at(x, y), b.at(x, y)) << "pixel " << x << "," << y;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no pm::Error thrown";
    return "";
}

TEST_F(ImageIo, PfmRoundTripIsExact) {
    const Image image = testImage();
    writeImage(dir_ / "a.pfm", image, 3.0f);  // exposure must not apply to linear formats
    expectSamePixels(readImage(dir_ / "a.pfm"), image);
    EXPECT_EQ(entries(dir_), std::vector<std::string>{"a.pfm"});
}

TEST_F(ImageIo, PfmRowsRunBottomToTopLittleEndian) {
    const Image image = testImage();
    writeImage(dir_ / "a.pfm", image);
    const std::string bytes = test::readFile(dir_ / "a.pfm");
    const std::string header = "PF\n3 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 3 * 2 * 3 * 4);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    // The first stored row is the image's bottom row (y = 1), then the top row.
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + header.size();
    for (int row = 0; row < 2; ++row)
        for (int x = 0; x < 3; ++x)
            for (int c = 0; c < 3; ++c, p += 4) {
                const uint32_t bits = p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24;
                float v;
                std::memcpy(&v, &bits, 4);
                EXPECT_EQ(v, image.at(x, 1 - row)[c]) << x << "," << row << "," << c;
            }
}

TEST_F(ImageIo, PfmReadsBigEndianAndOneChannel) {
    // "Pf": one channel, positive scale: big-endian. 2x2, rows bottom to top: 1, 2 / 3, 4.
    std::string bytes = "Pf\n2 2\n1.0\n";
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) {
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        for (int shift = 24; shift >= 0; shift -= 8) bytes.push_back(char(bits >> shift));
    }
    writeFile(dir_ / "g.pfm", bytes);
    const Image image = readImage(dir_ / "g.pfm");
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 2);
    EXPECT_EQ(image.at(0, 1), RGB(1.0f));  // bottom-left
    EXPECT_EQ(image.at(1, 1), RGB(2.0f));
    EXPECT_EQ(image.at(0, 0), RGB(3.0f));  // top-left
    EXPECT_EQ(image.at(1, 0), RGB(4.0f));
}

TEST_F(ImageIo, PfmMalformedFilesAreClearErrors) {
    writeImage(dir_ / "a.pfm", testImage());
    const std::string good = test::readFile(dir_ / "a.pfm");
    const fs::path bad = dir_ / "bad.pfm";

    writeFile(bad, good.substr(0, good.size() - 1));
    EXPECT_EQ(errorOf([&] { readImage(bad); }),
              bad.string() + ": truncated PFM: expected 72 bytes of pixel data, found 71");
    writeFile(bad, "PF\n3 2\n-1.0");
    EXPECT_EQ(errorOf([&] { readImage(bad); }), bad.string() + ": truncated PFM: no pixel data");
    writeFile(bad, "P6\n3 2\n255\n");
    EXPECT_NE(errorOf([&] { readImage(bad); }).find("not a PFM file"), std::string::npos);
    writeFile(bad, "PF\n3 x\n-1.0\n");
    EXPECT_EQ(errorOf([&] { readImage(bad); }),
              bad.string() + ": malformed PFM header: bad height 'x'");
    writeFile(bad, "PF\n0 2\n-1.0\n");
    EXPECT_NE(errorOf([&] { readImage(bad); }).find("bad size 0x2"), std::string::npos);
    writeFile(bad, "PF\n3 2\n0\n");
    EXPECT_NE(errorOf([&] { readImage(bad); }).find("scale must be"), std::string::npos);
    writeFile(bad, "");
    EXPECT_NE(errorOf([&] { readImage(bad); }).find("missing 'PF' or 'Pf'"), std::string::npos);
    EXPECT_EQ(errorOf([&] { readImage(dir_ / "none.pfm"); }),
              (dir_ / "none.pfm").string() + ": cannot open: No such file or directory");
}

TEST_F(ImageIo, ExrRoundTripIsExact) {
    const Image image = testImage();
    writeImage(dir_ / "a.exr", image, -2.0f);
    expectSamePixels(readImage(dir_ / "a.exr"), image);
    // The extension is matched case-insensitively.
    writeImage(dir_ / "b.EXR", image);
    expectSamePixels(readImage(dir_ / "b.EXR"), image);
    EXPECT_EQ(test::readFile(dir_ / "b.EXR").substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"a.exr", "b.EXR"}));
}

TEST_F(ImageIo, ExrMalformedFileIsAClearError) {
    writeImage(dir_ / "a.exr", testImage());
    const std::string good = test::readFile(dir_ / "a.exr");
    writeFile(dir_ / "bad.exr", good.substr(0, good.size() / 2));
    const std::string message = errorOf([&] { readImage(dir_ / "bad.exr"); });
    EXPECT_EQ(message.rfind((dir_ / "bad.exr").string() + ": cannot read OpenEXR file: ", 0), 0u)
        << message;
}

TEST_F(ImageIo, PngAppliesExposureSrgbAndClamp) {
    Image image(2, 2);
    image.at(0, 0) = RGB(0.1f, 0.001f, 0.25f);  // x2: 0.2, 0.002 (linear segment), 0.5
    image.at(1, 0) = RGB(0.75f, -1.0f, std::numeric_limits<float>::quiet_NaN());  // 1.5, <0, NaN
    image.at(0, 1) = RGB(0.02f, 0.18f, 1e9f);                                     // 0.04, 0.36
    image.at(1, 1) = RGB(0.0f);
    writeImage(dir_ / "a.png", image, 1.0f);
    const std::string bytes = test::readFile(dir_ / "a.png");
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

    int w = 0, h = 0, comp = 0;
    unsigned char* data = stbi_load((dir_ / "a.png").c_str(), &w, &h, &comp, 0);
    ASSERT_NE(data, nullptr);
    EXPECT_EQ(w, 2);
    EXPECT_EQ(h, 2);
    EXPECT_EQ(comp, 3);
    // Expected codes: round(255 * sRGB(2 * v)), sRGB(u) = 12.92 u below 0.0031308, else
    // 1.055 u^(1/2.4) - 0.055 (computed independently in double precision).
    const std::vector<int> expected = {124, 7, 188, 255, 0, 0, 56, 162, 255, 0, 0, 0};
    const std::vector<int> got(data, data + 12);
    stbi_image_free(data);
    EXPECT_EQ(got, expected);
}

TEST_F(ImageIo, LinearToSrgbEndpoints) {
    EXPECT_EQ(linearToSrgb8(0.0f), 0);
    EXPECT_EQ(linearToSrgb8(1.0f), 255);
    EXPECT_EQ(linearToSrgb8(0.5f), 188);
    EXPECT_EQ(linearToSrgb8(std::numeric_limits<float>::infinity()), 255);
}

TEST_F(ImageIo, UnknownOrMissingExtension) {
    const fs::path xyz = dir_ / "out.xyz";
    EXPECT_EQ(errorOf([&] { writeImage(xyz, testImage()); }),
              xyz.string() + ": unknown image extension '.xyz' (use .png, .exr or .pfm)");
    EXPECT_EQ(errorOf([&] { checkImageWritable(xyz); }),
              xyz.string() + ": unknown image extension '.xyz' (use .png, .exr or .pfm)");
    const fs::path none = dir_ / "out";
    EXPECT_EQ(errorOf([&] { writeImage(none, testImage()); }),
              none.string() + ": missing image extension (use .png, .exr or .pfm)");
    EXPECT_TRUE(entries(dir_).empty());
    EXPECT_EQ(supportedImageExtensions(), (std::vector<std::string>{".png", ".exr", ".pfm"}));
}

TEST_F(ImageIo, MissingDirectoryFailsWithoutLeavingFiles) {
    const fs::path target = dir_ / "nowhere" / "out.png";
    const std::string expected =
        target.string() + ": output directory '" + (dir_ / "nowhere").string() + "' does not exist";
    EXPECT_EQ(errorOf([&] { checkImageWritable(target); }), expected);
    EXPECT_EQ(errorOf([&] { writeImage(target, testImage()); }), expected);
    // A regular file where the directory should be.
    writeFile(dir_ / "file", "x");
    const fs::path underFile = dir_ / "file" / "out.pfm";
    EXPECT_EQ(errorOf([&] { writeImage(underFile, testImage()); }),
              underFile.string() + ": '" + (dir_ / "file").string() + "' is not a directory");
    // An existing directory as the target.
    fs::create_directory(dir_ / "d.exr");
    EXPECT_EQ(errorOf([&] { checkImageWritable(dir_ / "d.exr"); }),
              (dir_ / "d.exr").string() + ": is a directory");
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"d.exr", "file"}));
    EXPECT_TRUE(entries(dir_ / "d.exr").empty());
}

TEST_F(ImageIo, UnwritableDirectoryFailsWithoutLeavingFiles) {
    // Permission bits do not stop root, so as root use a directory the kernel refuses (/sys).
    fs::path dir = dir_ / "ro";
    if (::geteuid() == 0) {
        dir = "/sys";
    } else {
        fs::create_directory(dir);
        fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    }
    const int fd = ::open((dir / "probe").c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
    if (fd >= 0) {
        ::close(fd);
        ::unlink((dir / "probe").c_str());
        GTEST_SKIP() << dir << " is writable here";
    }
    const std::vector<std::string> before = entries(dir);
    for (const char* name : {"out.png", "out.exr", "out.pfm"}) {
        const fs::path target = dir / name;
        const std::string prefix =
            target.string() + ": cannot create a file in '" + dir.string() + "': ";
        const std::string check = errorOf([&] { checkImageWritable(target); });
        EXPECT_EQ(check.rfind(prefix, 0), 0u) << check;
        EXPECT_GT(check.size(), prefix.size()) << "the reason (strerror) is missing";
        const std::string write = errorOf([&] { writeImage(target, testImage()); });
        EXPECT_EQ(write, check);
    }
    EXPECT_EQ(entries(dir), before);
}

TEST_F(ImageIo, AtomicWriteKeepsOldFileWhenWriterThrows) {
    const fs::path target = dir_ / "out.pfm";
    writeFile(target, "old");
    const std::string message = errorOf([&] {
        writeFileAtomically(target, [](const fs::path& tmp) {
            std::ofstream(tmp, std::ios::binary) << "partial new content";
            throw std::runtime_error("encoder exploded");
        });
    });
    EXPECT_EQ(message, target.string() + ": cannot write: encoder exploded");
    EXPECT_EQ(test::readFile(target), "old");
    EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.pfm"});

    // A pm::Error from the writer passes through unchanged.
    EXPECT_EQ(errorOf([&] {
                  writeFileAtomically(target, [](const fs::path&) { throw Error("custom"); });
              }),
              "custom");
    EXPECT_EQ(test::readFile(target), "old");
    EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.pfm"});
}

TEST_F(ImageIo, AtomicWriteReplacesContent) {
    const fs::path target = dir_ / "stats.json";
    writeFile(target, "a much longer old content");
    writeFileAtomically(target, std::string_view("new"));
    EXPECT_EQ(test::readFile(target), "new");
    writeImage(dir_ / "out.pfm", testImage());
    writeImage(dir_ / "out.pfm", Image(1, 1));  // replaces the 3x2 image
    EXPECT_EQ(readImage(dir_ / "out.pfm").width, 1);
    checkWritable(dir_ / "x.json");
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"out.pfm", "stats.json"}));
}

TEST_F(ImageIo, EmptyOrInconsistentImageIsAnError) {
    EXPECT_EQ(errorOf([&] { writeImage(dir_ / "a.png", Image()); }),
              (dir_ / "a.png").string() + ": cannot write an empty image (0x0)");
    Image wrong(2, 2);
    wrong.pixels.pop_back();
    EXPECT_EQ(errorOf([&] { writeImage(dir_ / "a.exr", wrong); }),
              (dir_ / "a.exr").string() + ": image has 3 pixels, expected 2x2");
    EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(ImageIo, PngReadsBackWithinItsQuantisation) {
    Image image(3, 2);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const float v = static_cast<float>(i) / 6.0f;
        image.pixels[i] = RGB(v, 1 - v, 0.5f * v);
    }
    writeImage(dir_ / "a.png", image);
    const Image back = readImage(dir_ / "a.png");
    ASSERT_EQ(back.width, 3);
    ASSERT_EQ(back.height, 2);
    // 8-bit sRGB codes: half a code is 1/510, and the sRGB curve's slope is at most 2.4 in
    // linear per code unit near white: at most 0.0047 off.
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.pixels[i][c], image.pixels[i][c], 0.005f);
    EXPECT_THROW(readImage(dir_ / "missing.png"), Error);
}

}  // namespace
}  // namespace pm
