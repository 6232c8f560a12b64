#include <gtest/gtest.h>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"

namespace utto::io {
namespace {

std::string Header(int major, const std::string& dict) {
    std::string h = "\x93NUMPY";
    h += static_cast<char>(major);
    h += '\0';
    if (major == 1) {
        h += static_cast<char>(dict.size() & 0xFF);
        h += static_cast<char>(dict.size() >> 8);
    } else {
        for (int i = 0; i < 4; ++i) h += static_cast<char>((dict.size() >> (8 * i)) & 0xFF);
    }
    return h + dict;
}

template <typename T>
std::string Bytes(std::initializer_list<T> values) {
    std::string s;
    for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof(T));
    return s;
}

TEST(Npy, RoundTripFloat32) {
    testing::TempDir dir;
    core::MatrixXfR m(3, 2);
    m << 1, 2, 3, 4, 5, 6.5f;
    WriteNpy(dir.File("m.npy"), m);
    const core::MatrixXfR r = ReadNpyMatrix(dir.File("m.npy"));
    EXPECT_EQ(r, m);
    const NpyHeader h = ReadNpyHeader(dir.File("m.npy"));
    EXPECT_EQ(h.data_offset % 64, 0u);  // the header is padded to 64 bytes as numpy writes it
    EXPECT_EQ(h.shape, (std::vector<int64_t>{3, 2}));
}

TEST(Npy, ReadsEveryDtypeAndVersion) {
    testing::TempDir dir;
    const std::string d = "'fortran_order': False, 'shape': (2, 2), }\n";
    struct Case {
        int major;
        std::string descr;
        std::string data;
    };
    const std::vector<Case> cases = {
        {1, "<f8", Bytes<double>({1.0, -2.5, 3.0, 4.0})},
        {2, "<i4", Bytes<int32_t>({1, -2, 3, 4})},
        {3, "<i8", Bytes<int64_t>({1, -2, 3, 4})},
        {1, "|u1", Bytes<uint8_t>({1, 254, 3, 4})},
        {1, "<u2", Bytes<uint16_t>({1, 65535, 3, 4})},
        // float16: 1.0 = 0x3C00, -2.5 = 0xC100, 3.0 = 0x4200, 2^-24 (subnormal) = 0x0001
        {1, "<f2", Bytes<uint16_t>({0x3C00, 0xC100, 0x4200, 0x0001})},
    };
    for (const Case& c : cases) {
        const std::string path = dir.File("a.npy");
        testing::WriteBytes(path, Header(c.major, "{'descr': '" + c.descr + "', " + d) + c.data);
        std::vector<int64_t> shape;
        const std::vector<float> v = ReadNpyAsFloat(path, &shape);
        ASSERT_EQ(shape, (std::vector<int64_t>{2, 2})) << c.descr;
        EXPECT_FLOAT_EQ(v[0], 1.0f) << c.descr;
        EXPECT_FLOAT_EQ(v[2], 3.0f) << c.descr;
        if (c.descr == "<f8") {
            EXPECT_FLOAT_EQ(v[1], -2.5f);
        }
        if (c.descr == "|u1") {
            EXPECT_FLOAT_EQ(v[1], 254.0f);
        }
        if (c.descr == "<u2") {
            EXPECT_FLOAT_EQ(v[1], 65535.0f);
        }
        if (c.descr == "<f2") {
            EXPECT_FLOAT_EQ(v[1], -2.5f);
            EXPECT_FLOAT_EQ(v[3], std::ldexp(1.0f, -24));
        }
    }
}

TEST(Npy, ReadsIntegers) {
    testing::TempDir dir;
    std::vector<int32_t> ids = {3, 1, 4, 1, 5};
    WriteNpy(dir.File("i.npy"), ids.data(), {5});
    std::vector<int64_t> shape;
    EXPECT_EQ(ReadNpyAsInt(dir.File("i.npy"), &shape), (std::vector<int64_t>{3, 1, 4, 1, 5}));
    EXPECT_EQ(shape, (std::vector<int64_t>{5}));
}

void ExpectError(const std::string& path, const std::string& fragment) {
    try {
        ReadNpyMatrix(path);
        FAIL() << "expected an error mentioning " << fragment;
    } catch (const core::FileError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
}

TEST(Npy, MalformedInputs) {
    testing::TempDir dir;
    testing::WriteBytes(dir.File("a.npy"), "PK\x03\x04 not numpy");
    ExpectError(dir.File("a.npy"), "not a .npy");
    testing::WriteBytes(dir.File("b.npy"),
                        Header(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 4), }\n") +
                            Bytes<float>({1, 2}));
    ExpectError(dir.File("b.npy"), "truncated");
    testing::WriteBytes(dir.File("c.npy"),
                        Header(1, "{'descr': '<c8', 'fortran_order': False, 'shape': (1,), }\n") +
                            Bytes<float>({1, 2}));
    ExpectError(dir.File("c.npy"), "unsupported dtype");
    testing::WriteBytes(dir.File("d.npy"),
                        Header(1, "{'descr': '<f4', 'fortran_order': True, 'shape': (1, 1), }\n") +
                            Bytes<float>({1}));
    ExpectError(dir.File("d.npy"), "Fortran");
    testing::WriteBytes(dir.File("e.npy"),
                        Header(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }\n") +
                            Bytes<float>({1, 2}));
    ExpectError(dir.File("e.npy"), "2-D");
    testing::WriteBytes(dir.File("f.npy"), Header(4, "{}"));
    ExpectError(dir.File("f.npy"), "version");
    testing::WriteBytes(dir.File("g.npy"),
                        Header(1, "{'fortran_order': False, 'shape': (2,), }\n"));
    ExpectError(dir.File("g.npy"), "descr");
}

}  // namespace
}  // namespace utto::io
