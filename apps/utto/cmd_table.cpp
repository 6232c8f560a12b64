// utto table: the paper's Table 1 from `utto run` folders.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/eval_ground.hpp"
#include "utto/pipelines/results_index.hpp"
#include "utto/pipelines/table.hpp"

namespace utto::app {

void RegisterTable(CLI::App& app, const GlobalOptions& global) {
    struct Options {
        std::vector<std::string> runs;
        std::string markdown, csv, json;
        bool ground = false;
        pipelines::TableOptions table;
    };
    auto opt = std::make_shared<Options>();
    auto* cmd = app.add_subcommand(
        "table", "Table 1 (method x dataset, mIoU and mAcc in percent) from run folders");
    cmd->add_option("runs", opt->runs, "Folders written by utto run (shards may be given together)")
        ->required();
    cmd->add_option("--convention", opt->table.convention, "scannet | openscene")
        ->capture_default_str();
    cmd->add_option("--markdown", opt->markdown, "Write the Markdown table to this file");
    cmd->add_option("--csv", opt->csv, "Write the CSV table to this file");
    cmd->add_option(
        "--json", opt->json,
        "Write the run record (inputs, convention, cells with their scenes) to this file");
    cmd->add_flag("--ground", opt->ground,
                  "Table 3 instead: goal hit rates of `utto run --ground` folders or eval-ground "
                  "metrics files");
    cmd->callback([opt, &global]() {
        if (opt->ground) {
            const auto rows = pipelines::CollectGroundRows(opt->runs);
            const std::string md = pipelines::GroundTableMarkdown(rows);
            if (!opt->markdown.empty()) io::WriteTextAtomic(opt->markdown, md);
            if (!opt->json.empty()) {
                nlohmann::json doc = io::RunRecordHeader(CommandLine(), false);
                doc["inputs"] = opt->runs;
                for (const auto& [name, scores] : rows)
                    doc["rows"].push_back({{"method", name}, {"ground", scores.ToJson()}});
                io::WriteJson(opt->json, doc);
            }
            if (!global.quiet) std::cout << md;
            return;
        }
        const pipelines::Table t = pipelines::BuildTable(opt->runs, opt->table);
        const std::string md = pipelines::TableMarkdown(t);
        if (!opt->markdown.empty()) io::WriteTextAtomic(opt->markdown, md);
        if (!opt->csv.empty()) io::WriteTextAtomic(opt->csv, pipelines::TableCsv(t));
        if (!opt->json.empty())
            io::WriteTextAtomic(opt->json, pipelines::TableJson(t, CommandLine()));
        const std::string table_file = !opt->markdown.empty() ? opt->markdown
                                       : !opt->csv.empty()    ? opt->csv
                                                              : opt->json;
        if (!table_file.empty())  // index.html beside the tables, linking every scene's page
            pipelines::WriteResultsIndex(
                (std::filesystem::absolute(table_file).parent_path() / "index.html").string(),
                opt->runs);
        if (!global.quiet) std::cout << md;
    });
}

}  // namespace utto::app
