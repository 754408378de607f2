/// detail: JSON sections shared by the reports of several subcommands.
#pragma once
#include <nlohmann/json.hpp>

#include "hexflow/graph/pipeline.h"
#include "hexflow/graph/pointset_stage.h"

namespace hexflow::apps {

nlohmann::json point_set_json(const graph::PointSetStage& s);
nlohmann::json frame_field_json(const kernels::FrameFieldResult& f);
nlohmann::json remesh_json(const kernels::RemeshResult& r);
nlohmann::json tprime_json(const kernels::TPrimeResult& t);
nlohmann::json recombine_json(const kernels::RecombineStats& s, const std::vector<std::string>& template_names);
/// The whole pipeline: every section, the timings per stage and in the paper's columns.
nlohmann::json pipeline_json(const graph::PipelineResult& r);

}  // namespace hexflow::apps
