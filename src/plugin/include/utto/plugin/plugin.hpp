#pragma once
// Plugin modules: the code that needs a heavy library (LibTorch, Open3D) is built as a shared
// module of its own (lib<name>.so, one exported entry point) and loaded on first use, so that a
// command which never touches that library never loads it.
//
// A module is looked for, in order: in $UTTO_PLUGIN_DIR alone when it is set; else next to the
// running program, in <program folder>/../lib/utto, and in the build tree it was built in.

#include <string>
#include <vector>

namespace utto::plugin {

struct Module {
    std::string name;      ///< target name: the file is lib<name>.so
    std::string entry;     ///< the exported C function to return
    std::string provides;  ///< for messages: "the TorchScript and CLIP adapters"
};

/// The folders searched for modules, in order.
std::vector<std::string> SearchPath();

/// Loads `module` once per process (thread-safe) and returns the address of its entry point.
/// Throws core::FileError naming the module file, every folder searched and what to build or set
/// when no folder has it, or dlopen's own message when it is there but cannot be loaded.
void* Entry(const Module& module);

/// Throws core::FileError: the module's table has interface `found`, this build expects `expected`.
[[noreturn]] void ThrowAbiMismatch(const Module& module, int found, int expected);

/// The table a module's entry point returns (a struct whose first member is `int abi`), checked
/// against the interface version `abi` this build expects. Load once and keep the reference.
template <typename Table>
const Table& LoadTable(const Module& module, int abi) {
    using EntryFn = const Table* (*)();
    const Table* table = reinterpret_cast<EntryFn>(Entry(module))();
    if (table == nullptr || table->abi != abi)
        ThrowAbiMismatch(module, table != nullptr ? table->abi : -1, abi);
    return *table;
}

}  // namespace utto::plugin
