# The paper's LLM ablation (Table 1): which models write a MOPS program for push_circle that follows
# the prompt's instructions, asked through any OpenAI-compatible server. 5 seeds per model, no
# feedback round (the table judges the first program), the experiment's budget (1500 evaluations).
# `mops report` gives per model "first program ran" (it loaded, gave its parameters and, at least
# once, a plan: the paper's success rate) beside the task's success.
#
# The server is $MOPS_LLM_BASE_URL when set (e.g. a local vLLM or Ollama server, whose model names
# replace these), else OpenAI; the key is $OPENAI_API_KEY. Temperature 1: the five runs of a model
# are samples, not one answer five times.
#
#   MOPS_LLM_BASE_URL=http://localhost:8000/v1 mops sweep configs/paper/llm_ablation_push.yaml --jobs 2
#   mops report sweeps/llm_ablation_push
#
# Add method.options.budget=1 to measure only whether the programs run.
description: LLM ablation (Table 1) on push_circle over an OpenAI-compatible server (5 seeds)
base: ../experiments/push_circle.yaml
seeds: [1, 2, 3, 4, 5]
overrides:
  llm: openai
  llm.options.base_url_env: MOPS_LLM_BASE_URL
  llm.options.temperature: 1.0
  method.options.max_feedbacks: 0
axes:
  llm.options.model:
    - Qwen/Qwen2-VL-7B-Instruct
    - Qwen/Qwen2.5-14B-Instruct-1M
    - Qwen/Qwen2.5-Coder-32B-Instruct
    - Qwen/Qwen2.5-VL-72B-Instruct
    - deepseek-ai/DeepSeek-R1
    - gpt-3.5-turbo
    - gpt-4-turbo
    - gpt-4o-mini-2024-07-18
legends:
  "llm.options.model=Qwen/Qwen2-VL-7B-Instruct": "Qwen2-VL-7B-Instruct"
  "llm.options.model=Qwen/Qwen2.5-14B-Instruct-1M": "Qwen2.5-14B-Instruct-1M"
  "llm.options.model=Qwen/Qwen2.5-Coder-32B-Instruct": "Qwen2.5-Coder-32B-Instruct"
  "llm.options.model=Qwen/Qwen2.5-VL-72B-Instruct": "Qwen2.5-VL-72B-Instruct"
  "llm.options.model=deepseek-ai/DeepSeek-R1": "DeepSeek-R1"
  "llm.options.model=gpt-3.5-turbo": "GPT-3.5-turbo"
  "llm.options.model=gpt-4-turbo": "GPT-4-turbo"
  "llm.options.model=gpt-4o-mini-2024-07-18": "GPT-4o-mini"
