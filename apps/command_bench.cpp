int main_command_bench();
