# Documents from a results store alone (it links nothing of the engine but files and random
# numbers): tables, bootstrap intervals, figures, the HTML page, compare's gate, real-world
# tallies, Elo ratings from judgments; reports/judging/ makes the judgments.
atlas_library(atlas_reports evaluate_table.cpp store_rows.cpp item_check.cpp bootstrap.cpp report_data.cpp
              report_tables.cpp report_html.cpp write_report.cpp compare_runs.cpp table_text.cpp tally.cpp criteria.cpp
              judgments.cpp elo_fit.cpp elo_board.cpp)
target_link_libraries(atlas_reports PUBLIC atlas_io atlas_random nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen valijson)
target_compile_definitions(atlas_reports PRIVATE ATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The store's schemas, carried by the binary (item_check.cpp).
atlas_embed_text(${PROJECT_BINARY_DIR}/generated/reports/store_schemas.h
  kItemSchemaText ${PROJECT_SOURCE_DIR}/results/schema/item.schema.json
  kRecordSchemaText ${PROJECT_SOURCE_DIR}/results/schema/record.schema.json)
target_include_directories(atlas_reports PRIVATE ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(judging)
