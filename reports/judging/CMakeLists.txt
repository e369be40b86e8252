# Judging: pairings and bundles from the store's renders, external and automatic judges, the human
# judges' page (it reads the store and its images only, as the reports do).
atlas_library(atlas_judging judge_plan.cpp external_judge.cpp judge_run.cpp judge_page.cpp judgment_exchange.cpp)
target_link_libraries(atlas_judging PUBLIC atlas_reports atlas_image atlas_parallel)
