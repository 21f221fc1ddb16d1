int main_command_render();
