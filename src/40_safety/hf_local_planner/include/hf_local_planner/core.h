#pragma once
namespace hf_local_planner { const char* version(); }
